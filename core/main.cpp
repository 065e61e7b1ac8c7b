#include <csignal>

#include "core/cli.hpp"

int main(int argc, char** argv) {
  // A write past the file-size limit (ulimit -f) fails with EFBIG, as a full disk does, and the
  // writer says so; the default action of SIGXFSZ would kill the run with its files half-closed.
  std::signal(SIGXFSZ, SIG_IGN);
  return hf::cli_main(argc, argv);
}
