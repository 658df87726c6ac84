#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "kernels/errors.h"
#include "models/core/params.h"

using dm642::Config;
using dm642::InputError;

namespace {
std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Params, DefaultsOfDesignContract) {
    Config c;
    EXPECT_DOUBLE_EQ(c.get_double("cpu.clock_mhz"), 600);
    EXPECT_DOUBLE_EQ(c.get_double("emif.clock_mhz"), 133);
    EXPECT_EQ(c.get_int("emif.width_bits"), 64);
    EXPECT_DOUBLE_EQ(c.get_double("sdram.refresh_us"), 15.6);
    EXPECT_EQ(c.get_int("vp.fifo_bytes"), 5120);
    EXPECT_TRUE(c.get_bool("vp.scale_half"));
    EXPECT_TRUE(c.get_bool("edma.enabled"));
    EXPECT_EQ(c.get_int("algo.window"), 15);
    EXPECT_EQ(c.get_int("algo.min_disparity"), 0);
    EXPECT_EQ(c.get_int("algo.max_disparity"), 48);
    EXPECT_DOUBLE_EQ(c.get_double("budget.frame_ms"), 39);
    for (const char* name : {"sdram.cas_latency", "sdram.trcd", "sdram.trp", "l2.cache_kb",
                             "vp.threshold_bytes", "edma.vp_priority", "run.frames"}) {
        EXPECT_NE(c.schema().find(name), nullptr) << name;
    }
}

TEST(Params, SetOverridesAndTypes) {
    Config c;
    c.set_assignment("cpu.clock_mhz=720");
    c.set_assignment("edma.vp_priority=urgent");
    c.set_assignment("l2.cache_kb = 128");
    EXPECT_DOUBLE_EQ(c.get_double("cpu.clock_mhz"), 720);
    EXPECT_EQ(c.get_string("edma.vp_priority"), "urgent");
    EXPECT_EQ(c.get_int("l2.cache_kb"), 128);
    EXPECT_FALSE(c.is_default("cpu.clock_mhz"));
    EXPECT_TRUE(c.is_default("emif.clock_mhz"));
}

TEST(Params, UnknownNameSuggestsNearest) {
    Config c;
    const std::string msg = error_of([&] { c.set_assignment("cpu.clock_mz=500"); });
    EXPECT_NE(msg.find("cpu.clock_mz"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean 'cpu.clock_mhz'"), std::string::npos) << msg;
    const std::string leaf = error_of([&] { c.set_assignment("window=15"); });
    EXPECT_NE(leaf.find("'algo.window'"), std::string::npos) << leaf;
}

TEST(Params, OutOfRangeAndWrongTypeAreRejected) {
    Config c;
    EXPECT_NE(error_of([&] { c.set_assignment("cpu.clock_mhz=0"); }).find("expected a number"),
              std::string::npos);
    EXPECT_NE(error_of([&] { c.set_assignment("cpu.clock_mhz=-600"); }), "");
    EXPECT_NE(error_of([&] { c.set_assignment("vp.fifo_bytes=12.5"); }), "");
    EXPECT_NE(error_of([&] { c.set_assignment("l2.cache_kb=48"); }).find("0|32|64|128|256"),
              std::string::npos);
    EXPECT_NE(error_of([&] { c.set_assignment("vp.scale_half=maybe"); }), "");
    EXPECT_NE(error_of([&] { c.set_assignment("edma.vp_priority=fast"); }), "");
    EXPECT_NE(error_of([&] { c.set_assignment("novalue"); }).find("NAME=VALUE"), std::string::npos);
}

TEST(Params, YamlIsFlattenedAndErrorsNameLineAndColumn) {
    Config c;
    c.load_yaml(YAML::Load("cpu:\n  clock_mhz: 500\nalgo:\n  window: 11\n"), "x.yaml");
    EXPECT_DOUBLE_EQ(c.get_double("cpu.clock_mhz"), 500);
    EXPECT_EQ(c.get_int("algo.window"), 11);
    const std::string msg =
        error_of([&] { c.load_yaml(YAML::Load("cpu:\n  clok_mhz: 500\n"), "x.yaml"); });
    EXPECT_NE(msg.find("x.yaml:2:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cpu.clock_mhz"), std::string::npos) << msg;
    const std::string list =
        error_of([&] { c.load_yaml(YAML::Load("cpu:\n  clock_mhz: [1, 2]\n"), "x.yaml"); });
    EXPECT_NE(list.find("expected a single value"), std::string::npos) << list;
}

TEST(Params, JsonHoldsEveryValueTyped) {
    Config c;
    const auto j = c.to_json();
    EXPECT_EQ(j.size(), c.schema().specs().size());
    EXPECT_TRUE(j["vp.scale_half"].is_boolean());
    EXPECT_TRUE(j["vp.fifo_bytes"].is_number_integer());
    EXPECT_TRUE(j["edma.vp_priority"].is_string());
}
