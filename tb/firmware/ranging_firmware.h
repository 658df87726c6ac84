// The ranging firmware of the paper (issue 5) as DSP/BIOS threads on the assembled Board:
//
//   init (in the ranging task, first thing after BIOS_start): VP0/VP1 capture words, linked
//   PaRAM rings of N frame buffers per FIFO in SDRAM (plan_capture), CIER/EER, MUXL (EDMA_INT
//   -> INT8), all written through the core's bus path so they cost what they cost.
//   edma_isr (HWI, INT8): reads and clears CIPR over the bus, counts completed fields per
//   camera and posts `field_ready` once per completed camera field.
//   ranging (TSK): waits for a new field of both cameras, owns the newest complete stereo
//   pair, reads CLK_gethtime, runs each kernel natively and charges its predicted cycles with
//   consume(cpu, stall) (preemptible), triangulates, reads CLK_gethtime, publishes a
//   FrameResult, releases the buffers.
//
// docs/firmware.md describes the threads, the ownership rule and what each kernel is charged.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kernels/pipeline.h"
#include "kernels/triangulation.h"
#include "models/board/board.h"
#include "models/board/capture_plan.h"
#include "models/c64x/cost_model.h"
#include "models/c64x/ranging_costs.h"

namespace dm642 {

struct KernelCycles {
    std::string name;  // the ranging_costs kernel name ("gaussian", ..., "triangulation")
    int64_t cpu_cycles = 0;
    int64_t stall_cycles = 0;            // L1D stalls (model) + external line fills (EMIF, as run)
    int64_t predicted_stall_cycles = 0;  // the cost model's estimate, idle EMIF
    int64_t line_fills = 0;              // external L2 line fills issued through the EMIF
};

struct FrameResult {
    uint64_t index = 0;                            // 0, 1, ... in publication order
    std::array<uint64_t, 2> field = {0, 0};        // field number per camera (0 = first captured)
    std::array<unsigned, 2> buffer = {0, 0};       // ring slot per camera
    std::array<sc_core::sc_time, 2> capture_time;  // when each field's last TR completed
    sc_core::sc_time start_time;                   // just after the first CLK_gethtime
    sc_core::sc_time end_time;                     // just after the second CLK_gethtime
    uint32_t htime_ticks = 0;                      // CLK_gethtime difference (CPU/8)
    double ranging_ms = 0;                         // htime_ticks / CLK_countspms
    std::vector<KernelCycles> kernels;             // in firmware order
    int64_t charged_cycles = 0;                    // sum of cpu + stall over kernels
    int64_t features = 0;
    int64_t valid_points = 0;  // disparities after both filters
    bool has_distance = false;
    double distance_mm = 0;       // median over the whole left view, when geometry is given
    uint64_t dropped_before = 0;  // stereo pairs skipped since the previous result
    // Cycles of HWIs (CLK tick, EDMA ISR, entry/exit included) that ran between the two
    // CLK_gethtime calls: the preemption inside the measured window.
    uint64_t preempted_cycles = 0;
    cv::Mat disparity;  // final map (CV_32FC1), with keep_maps or keep_stage_frames
    cv::Mat left;       // the captured Y field the task read (CV_8UC1), same condition
    // The paper's Fig. 9 steps and the right field, only for the first keep_stage_frames
    // results: matching alone, then after the confidence filter (CV_32FC1, kNoDisparity
    // where none); the right Y field (CV_8UC1).
    cv::Mat raw_disparity;
    cv::Mat after_confidence;
    cv::Mat right;
};

struct BufferRace {
    unsigned camera = 0;
    unsigned buffer = 0;
    unsigned channel = 0;
    sc_core::sc_time time;  // end of the EDMA transfer request that wrote into it
};

struct OwnershipInterval {
    unsigned camera = 0;
    unsigned buffer = 0;
    sc_core::sc_time begin;
    sc_core::sc_time end;
};

class RangingFirmware {
public:
    struct Config {
        unsigned ring_buffers = 3;  // frame buffers per FIFO (per camera and component)
        uint32_t sdram_address = 0x80000000u;
        int task_priority = 5;
        // Cycles of the ISR body besides its four CIPR bus accesses (bookkeeping, posts).
        uint64_t isr_body_cycles = 100;
        bool keep_maps = false;  // copy the disparity map and the left field into results
        // Results 0 .. keep_stage_frames-1 also keep the intermediate maps and the right field
        // (the report's Fig. 9 images and its host re-run); a count, not a flag, so a long run
        // does not hold a map per frame.
        uint64_t keep_stage_frames = 0;
        // Where the distance is measured: the median over this rectangle's valid points
        // (captured left-view pixels, clipped to the field); empty = the whole view.
        cv::Rect distance_roi;
        // Issue each kernel's external L2 line fills through the EMIF while it runs, so they
        // compete with the capture EDMA and the background traffic (c64x.l2_fills_via_emif);
        // off: charge the cost model's idle-bus estimate instead.
        bool l2_fills_via_emif = true;
        // run.fidelity=field: each field reaches its buffer as one TR when it completes.
        bool field_level = false;
        // Line fills issued back to back before the kernel's next piece of computation
        // (c64x.l2_fill_batch). The EMIF serves b_transport reservations in call order, so a
        // long batch would claim the bus ahead of masters that arrive meanwhile; small
        // batches keep the fills in simulated-time order with the EDMA and the traffic.
        unsigned fills_per_slice = 4;
        // Slices that end before any other process has work are spent without a wait each
        // (see charge()); off only to check that it changes nothing.
        bool run_ahead = true;
        PipelineParams pipeline;
        CostParams cost;
        // The host's CPU clock in seconds, read around the native kernels of every ranged
        // pair (host_kernel_cpu_s()): the run's cost split into kernels and platform is then
        // measured rather than inferred. Unset: nothing is measured. Host-side only; it
        // cannot change a simulated result.
        std::function<double()> host_cpu_clock;
    };
    using ResultSink = std::function<void(const FrameResult&)>;

    // Creates the OS objects on board.os() (call before sc_start). `config` is the platform
    // Config the Board was built from (capture plan); `fw` the firmware settings.
    RangingFirmware(Board& board, const dm642::Config& platform, const Config& fw,
                    std::optional<RectifiedGeometry> geometry, ResultSink sink);

    // Firmware settings from the platform parameters: algo.* into the pipeline,
    // the cost parameters (cost_params_from_config).
    static Config config_from(const dm642::Config& platform);

    const CapturePlan& plan() const { return plan_; }
    // Where the caller's next sc_start ends: slices are not run ahead to it or past it, so
    // no line fill is issued beyond the point where the simulation stops (SystemC shows the
    // end of an sc_start to sc_time_to_pending_activity() as nothing). Unset: no limit.
    void limit_run_ahead(const sc_core::sc_time& until) { run_ahead_until_ = until; }
    uint64_t frames_published() const { return published_; }
    uint64_t frames_dropped() const { return dropped_; }
    uint64_t fields_completed(unsigned camera) const { return fields_done_[camera]; }
    // Buffer races: the first kKeptRaces in full and the count of all, so an overloaded run
    // that races on every TR (80 a frame on a long traces/default run) keeps flat memory.
    static constexpr size_t kKeptRaces = 1024;
    const std::vector<BufferRace>& buffer_races() const { return races_; }
    uint64_t buffer_race_count() const { return race_count_; }
    // Called with each race as it is found (the trace keeps those inside its window).
    void add_race_observer(std::function<void(const BufferRace&)> observer) {
        race_observers_.push_back(std::move(observer));
    }
    const std::vector<OwnershipInterval>& ownership() const { return ownership_; }
    bool init_done() const { return init_done_; }
    uint64_t init_bus_errors() const { return init_bus_errors_; }
    uint64_t isr_bus_errors() const { return isr_bus_errors_; }
    // Field reads that went through the Bus as debug reads because the core had no DMI for
    // them (SDRAM behind the L2 cache), and those that failed.
    uint64_t debug_reads() const { return debug_reads_; }
    uint64_t read_errors() const { return read_errors_; }
    uint64_t fill_errors() const { return fill_errors_; }
    Task& task() { return *task_; }
    Hwi& isr() { return *isr_; }
    // With Config::host_cpu_clock: host CPU seconds the native kernels took inside the run,
    // over all ranged pairs and over the first one (which also pays for touching its fresh
    // buffers); without the clock both are 0.
    double host_kernel_cpu_s() const { return host_kernel_cpu_s_; }
    double host_first_pair_kernel_cpu_s() const { return host_first_pair_kernel_cpu_s_; }

private:
    static constexpr unsigned kCameras = 2;
    static constexpr unsigned kComponents = 3;
    static constexpr unsigned kLineFillBytes = 128;  // L2 line (dm642-facts.md 2, S6)

    void init(TaskContext& ctx);
    void isr_body(TaskContext& ctx);
    void task_body(TaskContext& ctx);
    void range_pair(TaskContext& ctx, uint64_t pair, uint64_t dropped);
    void charge(TaskContext& ctx, const PipelineWorkload& work, const char* kernel,
                FrameResult& result);
    // Where a pair's line fills stream from: the owned Y buffer of each camera.
    struct LineFillWindow {
        std::array<uint32_t, kCameras> base{};
        uint64_t lines_per_field = 1;
    };
    LineFillWindow line_fill_window(const FrameResult& pair) const;
    // Reads `count` L2 lines of the window through the EMIF as the L2 controller would,
    // arriving at simulated time `at` (>= now: later for a slice run ahead); returns the stall
    // in CPU cycles from `at`, which the caller then spends.
    uint64_t issue_line_fills(TaskContext& ctx, uint64_t count, const LineFillWindow& window,
                              const sc_core::sc_time& at);
    cv::Mat read_field(TaskContext& ctx, unsigned camera, unsigned buffer);
    // run.fidelity=field: whether the task owned `slot` of `camera` at any time since the
    // camera's last captured field began (the span its bytes took on the hardware).
    bool owned_while_field_arrived(unsigned camera, unsigned slot) const;
    void on_tr(const EdmaTrRecord& record);
    uint64_t hwi_cycles() const;

    Board& board_;
    Config fw_;
    std::optional<RectifiedGeometry> geometry_;
    ResultSink sink_;
    CapturePlan plan_;
    Semaphore* field_ready_ = nullptr;
    Task* task_ = nullptr;
    Hwi* isr_ = nullptr;

    // Per channel 0..63: completions so far and which camera/component it serves.
    std::array<uint64_t, 64> completions_{};
    std::array<int, 64> channel_camera_{};
    // ISR-maintained: completed fields per camera and the completion time of the newest one.
    std::array<uint64_t, kCameras> fields_done_{};
    std::array<std::vector<sc_core::sc_time>, kCameras> field_time_;
    // Probe: completed fields per channel, from the TR stream (drives the race check).
    std::array<uint64_t, 64> probe_fields_{};
    // Task state: the first stereo pair (field number) not yet consumed or dropped.
    uint64_t next_pair_ = 0;
    double host_kernel_cpu_s_ = 0;
    double host_first_pair_kernel_cpu_s_ = 0;
    // Ownership: ring slot owned per camera (-1 none).
    std::array<int, kCameras> owned_{-1, -1};
    std::vector<BufferRace> races_;
    uint64_t race_count_ = 0;
    std::vector<std::function<void(const BufferRace&)>> race_observers_;
    std::vector<OwnershipInterval> ownership_;
    uint64_t published_ = 0;
    uint64_t dropped_ = 0;
    bool init_done_ = false;
    uint64_t init_bus_errors_ = 0;
    uint64_t isr_bus_errors_ = 0;
    uint64_t debug_reads_ = 0;
    uint64_t read_errors_ = 0;
    uint64_t fill_cursor_ = 0;  // next line of the pair the line fills read (below its count)
    // predict_ranging_kernel is a pure function of the kernel and the workload (the pipeline
    // and cost parameters are fixed for the run), and a scene that repeats gives the same
    // workloads frame after frame: its predictions are kept (11% of the field level's
    // platform instructions on traces/default).
    using CostKey = std::pair<std::string, std::array<int64_t, 14>>;
    std::map<CostKey, std::optional<RangingKernelCost>> cost_cache_;
    const std::optional<RangingKernelCost>& kernel_cost(const PipelineWorkload& work,
                                                        const char* kernel);
    sc_core::sc_time run_ahead_until_ = sc_core::sc_max_time();
    uint64_t fill_errors_ = 0;
};

}  // namespace dm642
