#include "tb/cli/cli_support.h"

#include <iostream>

namespace dm642::cli {

void print_error(const std::string& message) {
    std::cerr << "dm642tb: " << message << "\n";
}

}  // namespace dm642::cli
