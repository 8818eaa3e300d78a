// lap: the command line of the seed program, flag for flag (docs/cli.md).
#include <iostream>
#include <string>
#include <vector>

#include "app/lap/lap_batch.h"

int main(int argc, char** argv) {
    return lapedit::lap::lap_main(std::vector<std::string>(argv + 1, argv + argc), std::cout,
                                  std::cerr);
}
