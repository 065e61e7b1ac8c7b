#include "core/cli.hpp"

int main(int argc, char** argv) {
  return hf::cli_main(argc, argv);
}
