#pragma once
// The identification's options as text (`biped identify`, `biped record`, the Python
// bindings): the parsers of the typed options (identify.h, settings.h, recorder.h),
// whose errors name the flag, and the translation of the library's errors, which name
// the options' fields, into the flags a user gave.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "biped/identify/identify.h"
#include "biped/identify/recorder.h"
#include "biped/identify/settings.h"
#include "biped/core/error.h"
#include "biped/io/csv.h"
#include "cli/flag_messages.h"

namespace biped::cli {

// The non-empty, trimmed items of a comma-separated list.
inline std::vector<std::string> listItems(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// "a.b,c.d": fittable paths, no duplicates, 1 to 12 of them.
inline std::vector<identify::Target> parseFitList(const std::string& list, const std::string& flag = "--fit") {
  std::vector<identify::Target> fit;
  std::vector<std::string> seen;
  for (const std::string& item : listItems(list)) {
    const auto t = identify::targetOf(item);
    if (!t) {
      std::string known;
      for (const auto& p : identify::ParameterSet::fittablePaths()) known += (known.empty() ? "" : ", ") + p;
      throw InputError(flag + " '" + item + "': not a fittable parameter (choose from " + known + ")");
    }
    for (const auto& s : seen)
      if (s == item) throw InputError(flag + " '" + item + "': listed twice");
    seen.push_back(item);
    fit.push_back(*t);
  }
  if (fit.empty()) throw InputError(flag + ": no parameters given");
  if (fit.size() > 12) throw InputError(flag + ": at most 12 parameters at once");
  return fit;
}

// The list as the command line writes it: "a.b,c.d".
inline std::string fitListText(const std::vector<identify::Target>& fit) {
  std::string s;
  for (auto t : fit) s += (s.empty() ? "" : ",") + identify::pathOf(t);
  return s;
}

// A prior list as --prior-sigma writes it: "links=0.1,ankle.damping=0.5" ("" none).
inline std::string priorSigmaText(const std::vector<identify::PriorSigma>& priors) {
  std::string s;
  for (const auto& p : priors)
    s += (s.empty() ? "" : ",") + (p.links ? std::string("links") : identify::pathOf(p.target)) + "=" +
         io::formatDouble(p.rel);
  return s;
}

// "PATH=REL,..." or "links=REL", REL > 0; "" none.
inline std::vector<identify::PriorSigma> parsePriorSigmas(const std::string& spec) {
  std::vector<identify::PriorSigma> out;
  for (const std::string& item : listItems(spec)) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError("--prior-sigma '" + item + "': expected PATH=REL or links=REL");
    const std::string key = item.substr(0, eq), num = item.substr(eq + 1);
    char* end = nullptr;
    const double rel = std::strtod(num.c_str(), &end);
    if (num.empty() || *end != '\0' || !(rel > 0) || !std::isfinite(rel))
      throw InputError("--prior-sigma '" + item + "': the relative sigma must be a number > 0");
    identify::PriorSigma p;
    p.rel = rel;
    p.links = key == "links";
    if (!p.links) {
      const auto t = identify::targetOf(key);
      if (!t) throw InputError("--prior-sigma '" + item + "': '" + key + "' is not a fittable parameter (or 'links')");
      p.target = *t;
    }
    out.push_back(p);
  }
  return out;
}

inline identify::FitMethod parseFitMethod(const std::string& s) {
  if (s == "equation") return identify::FitMethod::kEquation;
  if (s == "output") return identify::FitMethod::kOutput;
  if (s == "both") return identify::FitMethod::kBoth;
  throw InputError("--method '" + s + "': expected equation, output or both");
}

inline identify::RateUse parseRateUse(const std::string& s) {
  if (s == "auto") return identify::RateUse::kAuto;
  if (s == "angles") return identify::RateUse::kAngles;
  if (s == "rates") return identify::RateUse::kRates;
  throw InputError("--rates '" + s + "': expected auto, angles or rates");
}

inline identify::Scorer parseScorer(const std::string& s) {
  if (s == "biped") return identify::Scorer::kBiped;
  if (s == "dfki") return identify::Scorer::kDfki;
  if (s == "both") return identify::Scorer::kBoth;
  throw InputError("--score '" + s + "': expected biped, dfki or both");
}

inline identify::ExcitationKind parseExcitationKind(const std::string& s) {
  if (s == "multisine") return identify::ExcitationKind::kMultisine;
  if (s == "chirp") return identify::ExcitationKind::kChirp;
  if (s == "none") return identify::ExcitationKind::kNone;
  throw InputError("--excitation '" + s + "': expected multisine, chirp or none");
}

}  // namespace biped::cli
