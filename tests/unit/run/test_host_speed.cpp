// host.speed: the split of a run's CPU time into kernels and platform, and the native kernel
// re-run it is based on.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <opencv2/core.hpp>

#include "tb/run/host_speed.h"

namespace dm642 {
namespace {

TEST(HostSpeed, SplitsTheCpuTimePerRangedFrame) {
    // 2 s of CPU for 4 s simulated and 10 frames: 200 ms a frame, 50 of them in the kernels.
    const nlohmann::json j = host_speed_json(2.0, 3'000'000, 4.0, 10, 50.0);
    EXPECT_DOUBLE_EQ(j["cpu_s"].get<double>(), 2.0);
    EXPECT_DOUBLE_EQ(j["sim_to_cpu"].get<double>(), 2.0);
    EXPECT_EQ(j["delta_cycles"].get<uint64_t>(), 3'000'000u);
    EXPECT_DOUBLE_EQ(j["delta_cycles_per_cpu_s"].get<double>(), 1.5e6);
    EXPECT_DOUBLE_EQ(j["frame_cpu_ms"].get<double>(), 200.0);
    EXPECT_DOUBLE_EQ(j["kernel_ms"].get<double>(), 50.0);
    EXPECT_DOUBLE_EQ(j["platform_ms"].get<double>(), 150.0);
    EXPECT_DOUBLE_EQ(j["modelling_overhead"].get<double>(), 3.0);
}

TEST(HostSpeed, SplitMeasuredInsideTheRunIsPerRangedFrame) {
    // 2 s of CPU over 10 frames, of which the kernels took 0.5 s (0.08 s the first pair).
    const nlohmann::json j = host_speed_json(2.0, 100, 4.0, 10, 40.0, KernelsInRun{0.5, 0.08});
    EXPECT_DOUBLE_EQ(j["kernel_in_run_ms"].get<double>(), 50.0);
    EXPECT_DOUBLE_EQ(j["kernel_first_pair_ms"].get<double>(), 80.0);
    EXPECT_DOUBLE_EQ(j["platform_in_run_ms"].get<double>(), 150.0);
    // The native reference keeps its own fields.
    EXPECT_DOUBLE_EQ(j["platform_ms"].get<double>(), 160.0);
    const nlohmann::json none = host_speed_json(2.0, 100, 4.0, 0, 40.0, KernelsInRun{0.5, 0.1});
    EXPECT_FALSE(none.contains("kernel_in_run_ms"));
    EXPECT_FALSE(host_speed_json(2.0, 100, 4.0, 10, 40.0).contains("kernel_in_run_ms"));
}

TEST(HostSpeed, ProbeCountsThePageFaultsOfItsWindow) {
    // 64 fresh anonymous pages, each written once: one first-touch fault each (too small a
    // mapping for a transparent huge page, so never fewer).
    constexpr size_t kPages = 64;
    const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
    void* map =
        mmap(nullptr, kPages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(map, MAP_FAILED);
    auto* bytes = static_cast<volatile char*>(map);
    HostSpeedProbe probe;
    probe.start();
    for (size_t i = 0; i < kPages; ++i)
        bytes[i * page] = 1;
    probe.stop();
    munmap(map, kPages * page);
    EXPECT_GE(probe.minor_faults(), kPages);
    EXPECT_LT(probe.minor_faults(), 10 * kPages);
}

TEST(HostSpeed, OmitsTheSplitWithoutFramesOrKernelTime) {
    const nlohmann::json none = host_speed_json(1.0, 10, 1.0, 0, 5.0);
    EXPECT_FALSE(none.contains("frame_cpu_ms"));
    EXPECT_FALSE(none.contains("modelling_overhead"));
    const nlohmann::json no_kernel = host_speed_json(1.0, 10, 1.0, 4, std::nullopt);
    EXPECT_DOUBLE_EQ(no_kernel["frame_cpu_ms"].get<double>(), 250.0);
    EXPECT_FALSE(no_kernel.contains("kernel_ms"));
    // No CPU time measured: ratios are 0, not a division by zero.
    const nlohmann::json zero = host_speed_json(0.0, 10, 1.0, 0, std::nullopt);
    EXPECT_EQ(zero["sim_to_cpu"].get<double>(), 0.0);
    EXPECT_EQ(zero["delta_cycles_per_cpu_s"].get<double>(), 0.0);
}

TEST(HostSpeed, NativeKernelTimeNeedsTheCapturedFields) {
    FrameResult frame;
    PipelineParams params;
    EXPECT_FALSE(native_kernel_cpu_ms(frame, params).has_value());
    // A textured 96x64 pair (the right view shifted by 3 px) runs the real pipeline.
    params.window = 7;
    params.max_disparity = 15;
    frame.left = cv::Mat(64, 96, CV_8UC1);
    cv::randu(frame.left, 0, 256);
    frame.right = cv::Mat::zeros(64, 96, CV_8UC1);
    frame.left(cv::Rect(3, 0, 93, 64)).copyTo(frame.right(cv::Rect(0, 0, 93, 64)));
    const auto ms = native_kernel_cpu_ms(frame, params, 1);
    ASSERT_TRUE(ms.has_value());
    EXPECT_GE(*ms, 0.0);
    EXPECT_FALSE(native_kernel_cpu_ms(frame, params, 0).has_value());
}

}  // namespace
}  // namespace dm642
