#pragma once
// Output files are written whole or not at all: content goes to a temporary file in
// the same directory, is flushed, then renamed over the target. A run killed at any
// moment leaves either the previous complete file or the new complete one.
#include <initializer_list>
#include <string>
#include <string_view>

namespace biped::io {

// Writes `content` to `path` atomically. Throws std::runtime_error naming the path.
void writeFileAtomic(const std::string& path, const std::string& content);
// The same for content given in pieces (written one after the other, not joined).
void writeFileAtomic(const std::string& path, std::initializer_list<std::string_view> pieces);

// Reads a whole file. Throws InputError naming the path if it cannot be read.
std::string readFile(const std::string& path);

// Creates `dir` and its parents if missing. Throws naming the directory.
void ensureDirectory(const std::string& dir);

// "dir/name" (no doubled slash).
std::string joinPath(const std::string& dir, const std::string& name);

}  // namespace biped::io
