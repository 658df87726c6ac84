// `dm642tb params [--markdown]`: every parameter a scenario or --set may name, with its type,
// default, unit, range and source. docs/parameters.md is this command's --markdown output.
#include <iostream>

#include "models/core/params.h"
#include "tb/cli/cli_support.h"

namespace dm642::cli {

namespace {

std::string range_text(const ParamSpec& spec) {
    if (spec.type == ParamType::kBool)
        return "true, false";
    if (!spec.choices.empty()) {
        std::string text;
        for (const auto& c : spec.choices)
            text += (text.empty() ? "" : ", ") + c;
        return text;
    }
    auto fmt = [](double v) {
        std::string t = std::to_string(v);
        t.erase(t.find_last_not_of('0') + 1);
        if (!t.empty() && t.back() == '.')
            t.pop_back();
        return t;
    };
    return fmt(spec.min) + " .. " + fmt(spec.max);
}

}  // namespace

Command add_params_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand("params", "list every parameter (--set, scenario files)");
    auto markdown = std::make_shared<bool>(false);
    sub->add_flag("--markdown", *markdown, "print a Markdown table (docs/parameters.md)");
    return {sub, [markdown]() {
                const ParamSchema& schema = platform_param_schema();
                if (*markdown) {
                    std::cout << "| name | default | unit | range | description | source |\n"
                              << "|---|---|---|---|---|---|\n";
                    for (const ParamSpec& s : schema.specs()) {
                        std::cout << "| `" << s.name << "` | " << s.default_value << " | " << s.unit
                                  << " | " << range_text(s) << " | " << s.description << " | "
                                  << s.source << " |\n";
                    }
                } else {
                    for (const ParamSpec& s : schema.specs()) {
                        std::cout << s.name << " = " << s.default_value
                                  << (s.unit.empty() ? "" : " " + s.unit) << "  [" << range_text(s)
                                  << "]  " << s.description << "\n";
                    }
                }
                return static_cast<int>(kExitPass);
            }};
}

}  // namespace dm642::cli
