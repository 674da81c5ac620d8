#include <sys/stat.h>

#include "cli/command.h"
#include "io/error.h"

namespace biped::cli {

std::unique_ptr<Controller> makePolicyController(const std::string& path, const BipedModel&,
                                                 double) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError("unknown controller '" + path +
                     "' (expected none, lqr or the path of a policy.qtable file)");
  throw InputError(path + ": policy files are not supported by this build yet");
}

}  // namespace biped::cli
