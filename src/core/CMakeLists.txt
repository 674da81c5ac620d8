# What every area uses and that is not I/O: the error types, the deterministic random
# numbers and the thread pool. Headers only.
biped_library(core DEPS Threads::Threads)
