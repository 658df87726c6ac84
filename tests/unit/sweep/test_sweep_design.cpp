#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>

#include "kernels/errors.h"
#include "tb/sweep/sweep_design.h"

namespace dm642 {
namespace {

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

SweepSpec spec_of(std::vector<std::string> grids, SweepDesign design = SweepDesign::kFull,
                  std::vector<std::string> sets = {}) {
    SweepSpec spec;
    spec.scenario_path = "traces/default/scenario.yaml";
    spec.scenario_name = "default";
    spec.design = design;
    for (const std::string& g : grids)
        spec.axes.push_back(parse_grid(g));
    spec.sets = std::move(sets);
    return spec;
}

TEST(SweepGrid, ParsesNameAndLevelsInOrder) {
    const GridAxis a = parse_grid("cpu.clock_mhz=720, 500,600");
    EXPECT_EQ(a.name, "cpu.clock_mhz");
    EXPECT_EQ(a.values, (std::vector<std::string>{"720", "500", "600"}));
    const GridAxis p = parse_grid("edma.vp_priority=urgent,low");
    EXPECT_EQ(p.values.size(), 2u);
}

TEST(SweepGrid, UnknownNameSuggestsLikeSet) {
    const std::string e = error_of([] { parse_grid("cpu.clock_mz=500,600"); });
    EXPECT_EQ(e, "--grid: cpu.clock_mz: unknown parameter; did you mean 'cpu.clock_mhz'?");
    EXPECT_NE(error_of([] { parse_grid("window=15"); }).find("did you mean 'algo.window'"),
              std::string::npos);
}

TEST(SweepGrid, EveryLevelIsCheckedLikeTheParameter) {
    EXPECT_EQ(error_of([] { parse_grid("cpu.clock_mhz=600,0"); }),
              "--grid: cpu.clock_mhz: '0' is not valid: expected a number in [1, 2000] MHz");
    EXPECT_NE(error_of([] { parse_grid("l2.cache_kb=64,48"); }).find("one of 0|32|64|128|256"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_grid("edma.vp_priority=high,fast"); }).find("'fast'"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_grid("algo.window=15,,17"); }).find("empty level"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_grid("cpu.clock_mhz="); }).find("empty level"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_grid("cpu.clock_mhz"); }).find("expected NAME=V1,V2"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_grid("=1,2"); }).find("expected NAME=V1,V2"), std::string::npos);
}

TEST(SweepGrid, LevelsThatParseAlikeAreDuplicates) {
    EXPECT_NE(error_of([] { parse_grid("cpu.clock_mhz=600,600.0"); }).find("given twice"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_grid("vp.scale_half=true,on"); }).find("given twice"),
              std::string::npos);
}

TEST(SweepSpecCheck, AxisTwiceOrAlsoSetIsRefused) {
    EXPECT_NE(error_of([] {
                  validate_spec(spec_of({"algo.window=15,17", "algo.window=19"}));
              }).find("swept twice"),
              std::string::npos);
    EXPECT_NE(
        error_of([] {
            validate_spec(spec_of({"algo.window=15,17"}, SweepDesign::kFull, {"algo.window=19"}));
        }).find("also fixed with --set"),
        std::string::npos);
    EXPECT_NE(error_of([] {
                  validate_spec(spec_of({"algo.window=15,17"}, SweepDesign::kFull, {"cpu.clk=1"}));
              }).find("did you mean 'cpu.clock_mhz'"),
              std::string::npos);
    SweepSpec empty = spec_of({});
    EXPECT_NE(error_of([&] { validate_spec(empty); }).find("at least one --grid"),
              std::string::npos);
}

TEST(SweepSpecCheck, HugeDesignsAreRefusedWithoutOverflow) {
    std::string levels;
    for (int v = 1; v <= 100; ++v)
        levels += (v > 1 ? "," : "") + std::to_string(v);
    const SweepSpec spec = spec_of({"run.frames=" + levels, "camera.jitter_seed=" + levels,
                                    "sdram.trcd=1,2,3,4,5,6", "sdram.trp=1,2,3,4,5,6"});
    EXPECT_NE(error_of([&] { validate_spec(spec); }).find("more than 100000 points"),
              std::string::npos);
    SweepSpec ofat = spec;
    ofat.design = SweepDesign::kOfat;
    EXPECT_EQ(error_of([&] { validate_spec(ofat); }), "");
    EXPECT_EQ(generate_points(ofat).size(), 1u + 99 + 99 + 5 + 5);
}

TEST(SweepDesignGen, FullFactorialLastAxisFastest) {
    const SweepSpec spec = spec_of({"cpu.clock_mhz=500,600,720", "l2.cache_kb=0,64"},
                                   SweepDesign::kFull, {"run.frames=2"});
    const std::vector<SweepPoint> points = generate_points(spec);
    ASSERT_EQ(points.size(), 6u);
    const std::vector<std::vector<size_t>> expected = {{0, 0}, {0, 1}, {1, 0},
                                                       {1, 1}, {2, 0}, {2, 1}};
    std::set<std::vector<size_t>> distinct;
    for (size_t i = 0; i < points.size(); ++i) {
        EXPECT_EQ(points[i].index, i);
        EXPECT_EQ(points[i].levels, expected[i]);
        distinct.insert(points[i].levels);
    }
    EXPECT_EQ(distinct.size(), 6u);
    EXPECT_EQ(points[3].id, "p0003");
    EXPECT_EQ(points[3].assignments,
              (std::vector<std::string>{"run.frames=2", "cpu.clock_mhz=600", "l2.cache_kb=64"}));
}

TEST(SweepDesignGen, OfatVariesOneAxisFromTheBase) {
    const SweepSpec spec =
        spec_of({"algo.window=15,11,19", "algo.max_disparity=48,32"}, SweepDesign::kOfat);
    const std::vector<SweepPoint> points = generate_points(spec);
    ASSERT_EQ(points.size(), 4u);
    EXPECT_EQ(points[0].levels, (std::vector<size_t>{0, 0}));
    EXPECT_EQ(points[1].levels, (std::vector<size_t>{1, 0}));
    EXPECT_EQ(points[2].levels, (std::vector<size_t>{2, 0}));
    EXPECT_EQ(points[3].levels, (std::vector<size_t>{0, 1}));
    EXPECT_EQ(points[3].assignments,
              (std::vector<std::string>{"algo.window=15", "algo.max_disparity=32"}));
}

TEST(SweepDesignGen, PointsSkipTraceAndHostTimingUnlessTheSweepNamesThem) {
    SweepSpec plain = spec_of({"cpu.clock_mhz=500,600"}, SweepDesign::kFull, {"run.frames=2"});
    add_sweep_point_defaults(plain);
    EXPECT_EQ(plain.sets, (std::vector<std::string>{"run.frames=2", "run.trace=false",
                                                    "run.figures=false", "run.host_timing=false"}));
    add_sweep_point_defaults(plain);  // named now: nothing added twice
    EXPECT_EQ(plain.sets.size(), 4u);
    validate_spec(plain);
    EXPECT_EQ(generate_points(plain)[1].assignments.back(), "cpu.clock_mhz=600");

    SweepSpec chosen =
        spec_of({"run.trace=true,false"}, SweepDesign::kFull, {" run.host_timing = true"});
    add_sweep_point_defaults(chosen);
    EXPECT_EQ(chosen.sets,
              (std::vector<std::string>{" run.host_timing = true", "run.figures=false"}));
    validate_spec(chosen);  // a default added beside an axis would be refused here
}

TEST(SweepDesignGen, IdsWidenWithThePointCount) {
    std::string levels;
    for (int v = 1; v <= 120; ++v)
        levels += (v > 1 ? "," : "") + std::to_string(v);
    const SweepSpec spec =
        spec_of({"run.frames=" + levels, "sdram.trcd=1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16",
                 "sdram.trp=1,2,3,4,5,6"});
    const std::vector<SweepPoint> points = generate_points(spec);
    ASSERT_EQ(points.size(), 120u * 16 * 6);
    EXPECT_EQ(points.front().id, "p00000");
    EXPECT_EQ(points.back().id, "p11519");
}

TEST(SweepShard, ParsesAndPartitionsEveryPointOnce) {
    EXPECT_EQ(parse_shard("2/3").index, 2u);
    EXPECT_EQ(parse_shard("2/3").count, 3u);
    for (const char* bad : {"0/3", "4/3", "1/0", "a/2", "1", "1/2/3", "-1/2", "1 /2", "/2", ""})
        EXPECT_NE(error_of([&] { parse_shard(bad); }).find("--shard"), std::string::npos) << bad;
    for (size_t n = 1; n <= 5; ++n) {
        for (size_t point = 0; point < 23; ++point) {
            size_t owners = 0;
            for (size_t i = 1; i <= n; ++i)
                owners += Shard{i, n}.contains(point);
            EXPECT_EQ(owners, 1u) << point << " of " << n;
        }
    }
}

TEST(SweepManifest, RoundTripsAndRejectsTampering) {
    const SweepSpec spec = spec_of({"cpu.clock_mhz=500,600", "edma.vp_priority=urgent,low"},
                                   SweepDesign::kOfat, {"run.frames=2"});
    const nlohmann::json j = spec_to_json(spec);
    const SweepSpec back = spec_from_json(j, "m.json");
    EXPECT_EQ(spec_to_json(back), j);
    nlohmann::json bad = j;
    bad["axes"][0]["values"][1] = "0";
    EXPECT_NE(
        error_of([&] { spec_from_json(bad, "m.json"); }).find("m.json: --grid: cpu.clock_mhz"),
        std::string::npos);
    bad = j;
    bad.erase("design");
    EXPECT_EQ(error_of([&] { spec_from_json(bad, "m.json"); }),
              "m.json: design: missing or of the wrong type");
    EXPECT_NE(error_of([&] { spec_from_json(nlohmann::json::array(), "m.json"); }), "");
}

TEST(SweepManifest, ReproduceCommandHasTheDesignButNoHostOptions) {
    const SweepSpec spec = spec_of({"cpu.clock_mhz=500,600"}, SweepDesign::kFull, {"run.frames=2"});
    EXPECT_EQ(reproduce_command(spec),
              "dm642tb sweep traces/default/scenario.yaml --grid cpu.clock_mhz=500,600 --set "
              "run.frames=2 --design full --out DIR");
    EXPECT_EQ(parse_design("ofat"), SweepDesign::kOfat);
    EXPECT_EQ(error_of([] { parse_design("random"); }), "--design: random: expected full or ofat");
}

}  // namespace
}  // namespace dm642
