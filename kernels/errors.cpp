#include "errors.h"

namespace dm642 {

std::string input_error_text(const std::string& file, const std::string& field,
                             const std::string& what) {
    std::string text;
    if (!file.empty())
        text += file + ": ";
    if (!field.empty())
        text += field + ": ";
    text += what;
    return text;
}

void throw_input_error(const std::string& file, const std::string& field, const std::string& what) {
    throw InputError(input_error_text(file, field, what));
}

}  // namespace dm642
