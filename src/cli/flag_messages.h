#pragma once
// The library's error messages name option fields (RecordOptions::duration_s) and
// overrides; the program's name its flags (--duration, --set). main() maps every
// InputError and SimulationError through flagMessage before printing it.
#include <cctype>
#include <string>
#include <utility>

namespace biped::cli {

// A library message with the options' field names replaced by their flags.
inline std::string flagMessage(std::string msg) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"IdentifyOptions::fit", "--fit"},
      {"IdentifyOptions::prior_sigma", "--prior-sigma"},
      {"IdentifyOptions::output.segment_s", "--segment"},
      {"IdentifyOptions::output.max_substep_s", "--substep"},
      {"IdentifyOptions::equation.huber", "--huber"},
      {"IdentifyOptions::equation.log_offsets", "--log-offsets"},
      {"IdentifyOptions::equation.pooled_weights", "--joint-weights pooled"},
      {"DifferentiatorOptions::half_window_s", "--window"},
      {"DifferentiatorOptions::degree", "--degree"},
      {"RecordOptions::duration_s", "--duration"},
      {"RecordOptions::rate_hz", "--rate"},
      {"RecordOptions::log_rate_hz", "--log-rate"},
      {"RecordOptions::log_jitter_s", "--log-jitter"},
      {"RecordOptions::noise", "--noise"},
      {"RecordOptions::quantization", "--quantization"},
      {"RecordOptions::outlier_fraction", "--outliers"},
      {"RecordOptions::lqr_mass", "--lqr-mass"},
      {"ExcitationOptions::f_min, f_max: need 0 < f_min < f_max", "--fmin, --fmax: need 0 < --fmin < --fmax"},
      {"ExcitationOptions::amplitude", "--amplitude"},
      {"IdentifyOptions::method", "--method"},
  };
  // Phrases of the library's override messages (io/yaml_fields.h) as the --set flag.
  static const std::pair<const char*, const char*> kPhrases[] = {
      {"(from an override)", "(from --set)"},
      {"override '", "--set '"},
      {": override ", ": --set "},
  };
  for (const auto& [phrase, flag] : kPhrases) {
    const std::string p = phrase;
    for (size_t at = msg.find(p); at != std::string::npos; at = msg.find(p, at + 1)) msg.replace(at, p.size(), flag);
  }
  if (msg.rfind("override ", 0) == 0) msg.replace(0, 9, "--set ");
  for (const auto& [field, flag] : kFlags) {
    const std::string f = field;
    for (size_t at = msg.find(f); at != std::string::npos; at = msg.find(f, at + 1)) {
      // Whole field names only (not a prefix of a longer one).
      const size_t end = at + f.size();
      if (end < msg.size() && (std::isalnum(static_cast<unsigned char>(msg[end])) || msg[end] == '_'))
        continue;
      msg.replace(at, f.size(), flag);
    }
  }
  return msg;
}

}  // namespace biped::cli
