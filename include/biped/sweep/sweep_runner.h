#pragma once
// Runs sweep cells and merges their results. Each cell writes DIR/cells/cell_NNNN.json
// (deterministic: no timings inside), so a local parallel run and a job array of
// `--index` runs followed by `collect` give the same results table, byte for byte.
#include <functional>
#include <string>

#include "biped/io/json.h"
#include "biped/sweep/sweep_spec.h"

namespace biped::sweep {

// Trains and evaluates cell `index`; returns its result document.
io::Json runCell(const SweepSpec& spec, size_t index);

// Writes DIR/sweep.yaml (the resolved spec; the same bytes from every writer).
void writeSpec(const SweepSpec& spec, const std::string& dir);
std::string cellPath(const std::string& dir, size_t index);

// Called as each cell finishes (from any thread, one call at a time): cells finished so
// far in this run, cells to run, the cell's index and its result document.
using CellDone = std::function<void(size_t done, size_t todo, size_t index, const io::Json& cell)>;

// Runs every cell not yet done on `threads` threads (one cell per thread at a time).
// Returns the number of cells run.
size_t runAll(const SweepSpec& spec, const std::string& dir, int threads, const CellDone& on_cell = {});

// The indices of DIR's cells without a result yet, comma-separated ("": none).
std::string missingCells(const std::string& dir);

// Merges DIR/cells/*.json into DIR/results.csv and DIR/results.md (mean ± spread
// over seeds per config and evaluation mass). Throws InputError listing missing cells.
// Returns the markdown table.
std::string collect(const std::string& dir);

}  // namespace biped::sweep
