#include "kernels/pipeline.h"

#include <chrono>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "kernels/errors.h"
#include "kernels/features.h"
#include "kernels/gaussian.h"
#include "kernels/sobel.h"

namespace dm642 {

namespace {

const char* kAlgoFile = "";  // parameters come from config/--set; the field names them

std::string image_size_text(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

class StageClock {
public:
    explicit StageClock(std::vector<StageTiming>& timing) : timing_(timing) {}
    // Closes the running stage under name and starts the next one.
    void lap(const std::string& name) {
        const auto now = std::chrono::steady_clock::now();
        timing_.push_back({name, std::chrono::duration<double, std::milli>(now - start_).count()});
        start_ = now;
    }

private:
    std::vector<StageTiming>& timing_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The frame's intermediate images that are not part of PipelineResult, kept per thread from one
// call to the next: a fresh 384x288 float map costs ~110 page faults on first touch, and
// allocating ~3 MB of fresh images per frame cost more CPU time than the matching itself
// (docs/accuracy.md). Each is fully rewritten by its stage before it is read.
struct FrameScratch {
    cv::Mat right_filtered;
    cv::Mat left_match;
    cv::Mat right_match;
    cv::Mat magnitude;
    cv::Mat direction;
    cv::Mat right_disparity;
};

FrameScratch& frame_scratch() {
    thread_local FrameScratch scratch;
    return scratch;
}

// The maps a PipelineResult hands to the caller are fresh per frame, and on the measuring VM
// the first-touch page faults of ~1.5 MB of fresh heap per 384x288 frame were a visible share
// of a call (docs/performance.md "Kernels"). This allocator keeps up to kKept freed buffers
// (kKeptBytes in all, so large images do not pin much memory) and hands one out again for the
// same byte size; otherwise it is OpenCV's standard allocator (cv::fastMalloc). It is never
// destroyed: maps the caller keeps still return their buffers to it, whenever they die.
class KeptBufferAllocator final : public cv::MatAllocator {
public:
    cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, size_t* step,
                           cv::AccessFlag flags, cv::UMatUsageFlags usage) const override {
        if (data0 != nullptr)  // caller-owned memory: nothing to keep
            return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data0, step, flags,
                                                        usage);
        size_t total = CV_ELEM_SIZE(type);
        for (int i = dims - 1; i >= 0; --i) {
            if (step != nullptr)
                step[i] = total;
            total *= static_cast<size_t>(sizes[i]);
        }
        auto* u = new cv::UMatData(this);
        u->data = u->origdata = take(total);
        u->size = total;
        return u;
    }
    bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override {
        return u != nullptr;
    }
    void deallocate(cv::UMatData* u) const override {
        if (u == nullptr)
            return;
        if (!(u->flags & cv::UMatData::USER_ALLOCATED))
            give(u->origdata, u->size);
        delete u;
    }

private:
    static constexpr size_t kKept = 16;  // > the five maps of a result, with room for a few
    static constexpr size_t kKeptBytes = size_t{64} << 20;
    uchar* take(size_t bytes) const {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            for (size_t i = 0; i < kept_.size(); ++i) {
                if (kept_[i].second == bytes) {
                    uchar* p = kept_[i].first;
                    kept_[i] = kept_.back();
                    kept_.pop_back();
                    kept_bytes_ -= bytes;
                    return p;
                }
            }
        }
        return static_cast<uchar*>(cv::fastMalloc(bytes));
    }
    void give(uchar* p, size_t bytes) const {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (kept_.size() < kKept && kept_bytes_ + bytes <= kKeptBytes) {
                kept_.emplace_back(p, bytes);
                kept_bytes_ += bytes;
                return;
            }
        }
        cv::fastFree(p);
    }
    mutable std::mutex mutex_;
    mutable std::vector<std::pair<uchar*, size_t>> kept_;
    mutable size_t kept_bytes_ = 0;
};

cv::MatAllocator* result_allocator() {
    static cv::MatAllocator* const allocator = new KeptBufferAllocator();  // never freed
    return allocator;
}

}  // namespace

void validate_pipeline_params(const PipelineParams& p, int width, int height) {
    auto fail = [](const std::string& field, const std::string& what) {
        throw_input_error(kAlgoFile, field, what);
    };
    if (width <= 0 || height <= 0)
        fail("image", "empty image " + image_size_text(width, height));
    if (p.gauss_size < 1 || p.gauss_size % 2 == 0) {
        fail("algo.gauss_size", std::to_string(p.gauss_size) + " is not an odd size >= 1");
    }
    if (!(p.gauss_sigma > 0))
        fail("algo.gauss_sigma", "expected a positive sigma");
    if (p.window % 2 == 0) {
        fail("algo.window", std::to_string(p.window) + " is even; expected an odd window");
    }
    if (p.window < 3) {
        fail("algo.window", std::to_string(p.window) + " is below 3; expected an odd window >= 3");
    }
    if (p.window > width || p.window > height) {
        fail("algo.window", std::to_string(p.window) + " is larger than the " +
                                image_size_text(width, height) + " image");
    }
    if (p.min_disparity < 0) {
        fail("algo.min_disparity", std::to_string(p.min_disparity) + " is negative; expected >= 0");
    }
    if (p.min_disparity > p.max_disparity) {
        fail("algo.min_disparity", std::to_string(p.min_disparity) +
                                       " is above algo.max_disparity " +
                                       std::to_string(p.max_disparity));
    }
    if (p.max_disparity >= width) {
        fail("algo.max_disparity", std::to_string(p.max_disparity) +
                                       " is not below the image width " + std::to_string(width));
    }
    if (p.edge_threshold < 0) {
        fail("algo.edge_threshold",
             std::to_string(p.edge_threshold) + " is negative; expected >= 0 (0 = default)");
    }
    if (p.uniqueness_pct < 0 || p.uniqueness_pct > 1000) {
        fail("algo.uniqueness_pct", std::to_string(p.uniqueness_pct) + " is outside 0..1000");
    }
    if (p.confidence_region < 0) {
        fail("algo.confidence_region",
             std::to_string(p.confidence_region) + " is negative; expected >= 0 (0 = default)");
    }
    if (!(p.confidence_delta > 0))
        fail("algo.confidence_delta", "expected a positive delta");
    if (p.confidence_threshold != p.confidence_threshold) {
        fail("algo.confidence_threshold", "is not a number");
    }
    if (p.prefilter_cap < 0 || p.prefilter_cap > 127) {
        fail("algo.prefilter_cap", std::to_string(p.prefilter_cap) + " is outside 0..127");
    }
}

MatchParams pipeline_match_params(const PipelineParams& params) {
    MatchParams m;
    m.window = params.window;
    m.min_disparity = params.min_disparity;
    m.max_disparity = params.max_disparity;
    m.subpixel = params.subpixel;
    m.uniqueness_pct = params.uniqueness_pct;
    return m;
}

ConfidenceParams pipeline_confidence_params(const PipelineParams& params) {
    ConfidenceParams c;
    c.region = params.confidence_region > 0 ? params.confidence_region : params.window;
    c.threshold =
        params.confidence_threshold > 0 ? params.confidence_threshold : kDefaultConfidenceThreshold;
    c.delta = params.confidence_delta;
    return c;
}

void pipeline_prefilter(const cv::Mat& gaussian, const PipelineParams& params, cv::Mat& dst) {
    if (params.prefilter_cap == 0) {
        dst = gaussian.clone();
    } else {
        prefilter_xsobel(gaussian, params.prefilter_cap, dst);
    }
}

int pipeline_edge_threshold(const cv::Mat& magnitude, const PipelineParams& params) {
    return params.edge_threshold > 0 ? params.edge_threshold : default_edge_threshold(magnitude);
}

PipelineResult run_pipeline(const cv::Mat& left, const cv::Mat& right,
                            const PipelineParams& params) {
    if (left.empty() || right.empty())
        throw_input_error("", "image", "empty input image");
    if (left.type() != CV_8UC1 || right.type() != CV_8UC1) {
        throw_input_error("", "image", "expected 8-bit single-channel (grey) images");
    }
    if (left.size() != right.size()) {
        throw_input_error("", "image",
                          "left " + image_size_text(left.cols, left.rows) + " and right " +
                              image_size_text(right.cols, right.rows) + " differ in size");
    }
    validate_pipeline_params(params, left.cols, left.rows);

    PipelineResult result;
    for (cv::Mat* m : {&result.disparity, &result.raw_disparity, &result.after_confidence,
                       &result.left_filtered, &result.feature_mask})
        m->allocator = result_allocator();
    PipelineWorkload& work = result.workload;
    work.width = left.cols;
    work.height = left.rows;
    work.window = params.window;
    work.disparities = params.max_disparity - params.min_disparity + 1;
    StageClock clock(result.timing);

    const GaussianKernel kernel = make_gaussian_kernel(params.gauss_size, params.gauss_sigma);
    work.gauss_taps = static_cast<int>(kernel.taps.size());
    FrameScratch& scratch = frame_scratch();
    cv::Mat& right_filtered = scratch.right_filtered;
    gaussian_blur(left, result.left_filtered, kernel);
    gaussian_blur(right, right_filtered, kernel);
    clock.lap("gaussian");

    cv::Mat& left_match = scratch.left_match;
    cv::Mat& right_match = scratch.right_match;
    pipeline_prefilter(result.left_filtered, params, left_match);
    pipeline_prefilter(right_filtered, params, right_match);
    clock.lap("prefilter");

    cv::Mat& magnitude = scratch.magnitude;
    cv::Mat& direction = scratch.direction;
    sobel_8dir(result.left_filtered, magnitude, direction);
    clock.lap("sobel");

    work.feature_pixels =
        select_features(magnitude, pipeline_edge_threshold(magnitude, params), result.feature_mask);
    clock.lap("features");

    // One sweep gives both views (match_sad_both); the right map is searched where the check
    // could read it for the raw left map, a superset of what it reads after the confidence
    // filter, so the result equals running match_sad(kRight) after the filter.
    const MatchParams match = pipeline_match_params(params);
    const cv::Mat search_mask = params.dense ? cv::Mat() : result.feature_mask;
    cv::Mat& right_disparity = scratch.right_disparity;
    MatchStats right_stats;
    const bool lr = params.lr_max_diff >= 0;
    const MatchStats left_stats =
        lr ? match_sad_both(left_match, right_match, search_mask, match, result.raw_disparity,
                            right_disparity, &right_stats)
           : match_sad(left_match, right_match, search_mask, match, MatchReference::kLeft,
                       result.raw_disparity);
    work.left_searches = left_stats.searches;
    work.left_matches = left_stats.matches;
    work.right_searches = right_stats.searches;
    work.right_matches = right_stats.matches;
    clock.lap("match");

    if (params.confidence_threshold < 0) {
        result.raw_disparity.copyTo(result.after_confidence);
        work.valid_after_confidence = left_stats.matches;
    } else {
        const ConfidenceStats conf =
            confidence_filter(result.left_filtered, result.raw_disparity,
                              pipeline_confidence_params(params), result.after_confidence);
        work.confidence_regions = conf.regions;
        work.valid_after_confidence = conf.survivors;
    }
    clock.lap("confidence");

    if (!lr) {
        result.after_confidence.copyTo(result.disparity);
        work.valid_after_lr = work.valid_after_confidence;
        return result;
    }
    const LeftRightStats lrs = left_right_filter(result.after_confidence, right_disparity,
                                                 params.lr_max_diff, result.disparity);
    work.valid_after_lr = lrs.survivors;
    clock.lap("left_right");
    return result;
}

}  // namespace dm642
