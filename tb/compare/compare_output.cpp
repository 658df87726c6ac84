// The two renderings of a Comparison: Markdown for people, JUnit XML for CI. Both are functions
// of the comparison only (no time stamps, no host names), so the same reports give the same
// bytes.
#include <fmt/format.h>

#include <cmath>
#include <map>

#include "tb/compare/compare.h"

namespace dm642 {

namespace {

std::string value_text(const Figure& f, const std::optional<double>& v) {
    if (!v)
        return "n/a";
    switch (f.kind) {
        case FigureKind::kCount:
            return fmt::format("{:.0f}", *v);
        case FigureKind::kTime:
        case FigureKind::kAccuracy:
        case FigureKind::kUtilization:
            return fmt::format("{:.4f}", *v);
        case FigureKind::kCycles:
            return fmt::format("{:.1f}", *v);
        case FigureKind::kCheck:
            return *v != 0 ? "pass" : "FAIL";
        case FigureKind::kHost:
            return fmt::format("{:.3f}", *v);
    }
    return "?";
}

std::string delta_text(const Figure& f) {
    if (!f.baseline || !f.current || f.kind == FigureKind::kCheck)
        return "";
    const double d = *f.current - *f.baseline;
    const std::string sign = d > 0 ? "+" : "";
    return sign + value_text(f, d);
}

std::string delta_pct_text(const Figure& f) {
    if (f.kind == FigureKind::kCheck)
        return "";
    if (const auto p = f.delta_pct())
        return fmt::format("{:+.2f}%", *p);
    return f.baseline && f.current ? "+inf" : "";
}

std::string tolerance_text(const Figure& f) {
    switch (f.kind) {
        case FigureKind::kCount:
            return "exact";
        case FigureKind::kCheck:
            return "pass stays pass";
        case FigureKind::kUtilization:
        case FigureKind::kHost:
            return "not gated";
        default:
            return fmt::format("{:g}%", f.tolerance_pct);
    }
}

std::string verdict_text(const Figure& f) {
    std::string v = verdict_name(f.verdict);
    if (f.verdict == Verdict::kRegression)
        v = "**" + v + "**";
    if (!f.note.empty())
        v += " (" + f.note + ")";
    return v;
}

std::string cell(std::string s) {
    std::string out;
    for (char c : s)
        out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
}

// "gaussian.cpu_cycles" -> {"gaussian", "cpu_cycles"}.
std::pair<std::string, std::string> split_kernel(const std::string& name) {
    const size_t dot = name.rfind('.');
    return {name.substr(0, dot), name.substr(dot + 1)};
}

std::string xml(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                // Control characters other than tab and newline are not allowed in XML 1.0.
                if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n')
                    out += ' ';
                else
                    out += c;
        }
    }
    return out;
}

std::string figure_line(const Figure& f) {
    std::string line = fmt::format("{}: baseline {}, new {}", f.name, value_text(f, f.baseline),
                                   value_text(f, f.current));
    const std::string pct = delta_pct_text(f);
    if (!pct.empty())
        line += fmt::format(" ({}, tolerance {})", pct, tolerance_text(f));
    line += std::string(": ") + verdict_name(f.verdict);
    if (!f.note.empty())
        line += " (" + f.note + ")";
    return line;
}

}  // namespace

std::vector<std::string> regression_lines(const Comparison& c) {
    std::vector<std::string> lines;
    for (const Figure& f : c.figures) {
        if (f.verdict == Verdict::kRegression)
            lines.push_back("REGRESSION " + figure_line(f));
    }
    return lines;
}

std::string comparison_markdown(const Comparison& c) {
    std::string md = fmt::format("# dm642tb compare: {}\n\n", c.scenario);
    md += fmt::format("- new: `{}`\n- baseline: `{}`\n", c.current_file, c.baseline_file);
    md += fmt::format(
        "- rule: a figure regresses when it moves in its worse direction beyond its tolerance "
        "(counts exact, times/cycles/range error {:g}% of the baseline); improvements pass; "
        "host and utilisation figures are never gated\n\n",
        c.tolerance_pct);
    const size_t regressions = c.regressions();
    if (regressions == 0) {
        md += fmt::format("**Verdict: PASS**: no regression in {} gated figures ({} better).\n",
                          c.gated(), c.improvements());
    } else {
        std::string names;
        for (const Figure& f : c.figures) {
            if (f.verdict == Verdict::kRegression)
                names += (names.empty() ? "" : ", ") + f.name;
        }
        md += fmt::format("**Verdict: REGRESSION**: {} of {} gated figures regressed: {}.\n",
                          regressions, c.gated(), names);
    }

    md +=
        "\n## KPIs (report summary)\n\n| KPI | baseline | new | delta | delta % | tolerance | "
        "verdict |\n|---|---|---|---|---|---|---|\n";
    for (const Figure& f : c.figures) {
        if (f.group != "kpi")
            continue;
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", cell(f.name),
                          value_text(f, f.baseline), value_text(f, f.current), delta_text(f),
                          delta_pct_text(f), tolerance_text(f), verdict_text(f));
    }

    md += "\n## Checks\n\n| check | baseline | new | verdict |\n|---|---|---|---|\n";
    for (const Figure& f : c.figures) {
        if (f.group != "check")
            continue;
        md += fmt::format("| {} | {} | {} | {} |\n", cell(f.name), value_text(f, f.baseline),
                          value_text(f, f.current), verdict_text(f));
    }

    md +=
        "\n## Kernels (mean CPU cycles per frame ranged)\n\n| kernel | cycles | baseline | new | "
        "delta % | tolerance | verdict |\n|---|---|---|---|---|---|---|\n";
    for (const Figure& f : c.figures) {
        if (f.group != "kernel")
            continue;
        const auto [kernel, metric] = split_kernel(f.name);
        const std::string what = metric == "cpu_cycles"     ? "cpu"
                                 : metric == "stall_cycles" ? "stall"
                                                            : "cpu + stall";
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", cell(kernel), what,
                          value_text(f, f.baseline), value_text(f, f.current), delta_pct_text(f),
                          tolerance_text(f), verdict_text(f));
    }

    md +=
        "\n## Host (wall clock of the machine that ran; never gated)\n\n| figure | baseline | "
        "new | delta % |\n|---|---|---|---|\n";
    for (const Figure& f : c.figures) {
        if (f.group != "host")
            continue;
        md += fmt::format("| {} | {} | {} | {} |\n", f.name, value_text(f, f.baseline),
                          value_text(f, f.current), delta_pct_text(f));
    }

    md += "\n## Config and scenario differences\n\n";
    if (c.differences.empty()) {
        md += "None: both reports ran the same parameters on the same scenario.\n";
    } else {
        md +=
            "Compared anyway (what-if against a baseline); `--strict-config` makes any of these "
            "an error.\n\n| field | baseline | new |\n|---|---|---|\n";
        for (const ReportDifference& d : c.differences)
            md += fmt::format("| {} | `{}` | `{}` |\n", cell(d.field), cell(d.baseline),
                              cell(d.current));
    }
    return md;
}

std::string comparison_junit(const Comparison& c) {
    struct Case {
        std::string classname;
        std::string name;
        std::vector<const Figure*> figures;
    };
    // One testcase per KPI and per check; one per kernel holding its cpu and stall figures.
    std::vector<Case> cases;
    std::map<std::string, size_t> kernel_case;
    const std::string suite = "dm642tb.compare." + c.scenario;
    for (const Figure& f : c.figures) {
        if (f.group == "host")
            continue;
        if (f.group == "kernel") {
            const std::string kernel = split_kernel(f.name).first;
            const auto it = kernel_case.find(kernel);
            if (it == kernel_case.end()) {
                kernel_case[kernel] = cases.size();
                cases.push_back({suite + ".kernel", kernel, {&f}});
            } else {
                cases[it->second].figures.push_back(&f);
            }
            continue;
        }
        cases.push_back({suite + "." + f.group, f.name, {&f}});
    }
    size_t failures = 0;
    size_t skipped = 0;
    for (const Case& k : cases) {
        bool failed = false;
        bool available = false;
        for (const Figure* f : k.figures) {
            failed |= f->verdict == Verdict::kRegression;
            available |= f->verdict != Verdict::kNotAvailable;
        }
        failures += failed;
        skipped += !failed && !available;
    }

    std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += fmt::format(
        "<testsuites name=\"dm642tb compare\" tests=\"{}\" failures=\"{}\" errors=\"0\" "
        "skipped=\"{}\" time=\"0\">\n",
        cases.size(), failures, skipped);
    x += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\" "
        "time=\"0\">\n",
        xml(suite), cases.size(), failures, skipped);
    x += "    <properties>\n";
    x += fmt::format("      <property name=\"new\" value=\"{}\"/>\n", xml(c.current_file));
    x += fmt::format("      <property name=\"baseline\" value=\"{}\"/>\n", xml(c.baseline_file));
    x += fmt::format("      <property name=\"tolerance_pct\" value=\"{:g}\"/>\n", c.tolerance_pct);
    x += "    </properties>\n";
    for (const Case& k : cases) {
        x += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"0\">\n",
                         xml(k.classname), xml(k.name));
        std::string out;
        std::string failed;
        bool available = false;
        for (const Figure* f : k.figures) {
            out += figure_line(*f) + "\n";
            available |= f->verdict != Verdict::kNotAvailable;
            if (f->verdict == Verdict::kRegression)
                failed += (failed.empty() ? "" : "; ") + figure_line(*f);
        }
        if (!failed.empty())
            x += fmt::format("      <failure type=\"regression\" message=\"{}\">{}</failure>\n",
                             xml(failed), xml(out));
        else if (!available)
            x += "      <skipped message=\"no value in either report\"/>\n";
        x += fmt::format("      <system-out>{}</system-out>\n", xml(out));
        x += "    </testcase>\n";
    }
    std::string suite_out;
    for (const Figure& f : c.figures) {
        if (f.group == "host")
            suite_out += "host " + figure_line(f) + "\n";
    }
    for (const ReportDifference& d : c.differences)
        suite_out +=
            fmt::format("differs {}: baseline {}, new {}\n", d.field, d.baseline, d.current);
    x += fmt::format("    <system-out>{}</system-out>\n", xml(suite_out));
    x += "  </testsuite>\n</testsuites>\n";
    return x;
}

}  // namespace dm642
