#include "tb/cli/exit_codes.h"

#include <iostream>

namespace dm642::cli {

void print_error(const std::string& message) {
    std::cerr << "dm642tb: " << message << "\n";
}

}  // namespace dm642::cli
