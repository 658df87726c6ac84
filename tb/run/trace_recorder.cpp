#include "tb/run/trace_recorder.h"

#include <systemc>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "kernels/io.h"
#include "models/board/address_map.h"
#include "models/board/board.h"
#include "models/core/clock.h"
#include "models/core/params.h"
#include "tb/firmware/ranging_firmware.h"

namespace dm642 {

namespace {

uint64_t now_ps() {
    return to_ps(sc_core::sc_time_stamp());
}

const char* kind_name(ContextKind kind) {
    switch (kind) {
        case ContextKind::kHwi:
            return "HWI";
        case ContextKind::kSwi:
            return "SWI";
        case ContextKind::kTask:
            return "TSK";
    }
    return "?";
}

}  // namespace

TraceRecorder::TraceRecorder(Board& board, RangingFirmware& firmware, const Config& config)
    : board_(board), firmware_(firmware), enabled_(config.get_bool("run.trace")) {
    if (!enabled_)
        return;
    data_.fill_window_ps =
        static_cast<uint64_t>(std::llround(config.get_double("run.timeline_fill_us") * 1e6));
    const double window_ms = config.get_double("run.trace_ms");
    if (window_ms > 0)
        window_end_ps_ = static_cast<uint64_t>(std::llround(window_ms * 1e9));
    channel_fifo_.fill(-1);
    port_fifo_.assign(Board::kVideoPorts, {-1, -1, -1});
    for (const CaptureFifoPlan& f : firmware.plan().fifos) {
        if (f.port >= Board::kVideoPorts || f.component >= 3 || f.channel >= 64)
            continue;
        const auto index = static_cast<int>(data_.fifos.size());
        const uint32_t capacity =
            board.vport(f.port).fifo_capacity(static_cast<VpFifo>(f.component));
        data_.fifos.push_back({f.port, f.component, f.channel, capacity});
        channel_fifo_[f.channel] = index;
        port_fifo_[f.port][f.component] = index;
    }
    pending_.resize(data_.fifos.size());

    // The board's interrupt wiring: these lines are declared in waves.vcd even when silent.
    data_.irq_lines.push_back(kEdmaIrqEvent);
    for (const unsigned e : kTimerIrqEvent)
        data_.irq_lines.push_back(e);
    for (const unsigned e : kVpIrqEvent)
        data_.irq_lines.push_back(e);

    board.cpu().add_span_listener(
        [this](const ExecContext& ctx, const sc_core::sc_time& begin, const sc_core::sc_time& end) {
            on_span(ctx, begin, end);
        });
    board.cpu().add_ifr_observer([this](uint32_t ifr) {
        if (in_window(now_ps()))
            data_.ifr.push_back({now_ps(), ifr});
    });
    board.intc().add_event_observer([this](unsigned id) {
        if (id < irq_event::kCount && in_window(now_ps()))
            data_.irqs.push_back({id, now_ps()});
    });
    board.edma().add_tr_observer([this](const EdmaTrRecord& r) { on_tr(r); });
    // As they are found: the firmware keeps only the first races in full.
    firmware.add_race_observer([this](const BufferRace& r) {
        if (in_window(to_ps(r.time)))
            data_.races.push_back({r.camera, r.buffer, r.channel, to_ps(r.time)});
    });
    for (unsigned p = 0; p < Board::kVideoPorts; ++p) {
        board.vport(p).add_fill_observer(
            [this, p](VpFifo fifo, const sc_core::sc_time& t, uint32_t before, uint32_t after) {
                on_fill(p, static_cast<unsigned>(fifo), t, before, after);
            });
    }
}

void TraceRecorder::sync_contexts() {
    // Numbered in the core's creation order (not in order of first span), so track ids do not
    // depend on timing; contexts are only ever appended, so earlier indices stay valid.
    const auto& all = board_.cpu().contexts();
    for (size_t i = data_.contexts.size(); i < all.size(); ++i) {
        data_.contexts.push_back({all[i]->name(), kind_name(all[i]->kind()), all[i]->priority()});
        context_index_.emplace(all[i].get(), static_cast<uint32_t>(i));
    }
}

uint32_t TraceRecorder::label_index(const std::string& label) {
    const auto it = label_index_.find(label);
    if (it != label_index_.end())
        return it->second;
    const auto index = static_cast<uint32_t>(data_.labels.size());
    data_.labels.push_back(label);
    label_index_.emplace(label, index);
    return index;
}

void TraceRecorder::on_span(const ExecContext& ctx, const sc_core::sc_time& begin,
                            const sc_core::sc_time& end) {
    auto it = context_index_.find(&ctx);
    if (it == context_index_.end()) {
        sync_contexts();
        it = context_index_.find(&ctx);
        if (it == context_index_.end())
            return;
    }
    const uint64_t begin_ps = to_ps(begin);
    if (!in_window(begin_ps))
        return;
    // A span that runs past the window is cut at its end, like every other track.
    spans_.push_back(
        {it->second, label_index(ctx.activity()), begin_ps, std::min(to_ps(end), window_end_ps_)});
}

void TraceRecorder::on_fill(unsigned port, unsigned component, const sc_core::sc_time& t,
                            uint32_t level_before, uint32_t level_after) {
    if (port >= port_fifo_.size() || component >= 3 || port_fifo_[port][component] < 0)
        return;
    if (!in_window(to_ps(t)))
        return;
    const auto fifo = static_cast<size_t>(port_fifo_[port][component]);
    const uint64_t ps = to_ps(t);
    pending_[fifo].samples.push_back({static_cast<uint32_t>(fifo), ps, level_before});
    pending_[fifo].samples.push_back({static_cast<uint32_t>(fifo), ps, level_after});
}

void TraceRecorder::flush_fill(size_t fifo, bool coalesce) {
    std::vector<TraceData::FillSample>& s = pending_[fifo].samples;
    if (s.empty())
        return;
    if (!coalesce || s.size() <= 2) {
        fills_.insert(fills_.end(), s.begin(), s.end());
    } else {
        // The TR's bursts each give a level before and after: keep the highest (the first
        // one at or above every other) and the level the TR left behind.
        const auto peak = std::max_element(
            s.begin(), s.end(), [](const auto& a, const auto& b) { return a.level < b.level; });
        fills_.push_back(*peak);
        if (peak != s.end() - 1)
            fills_.push_back(s.back());
    }
    s.clear();
}

void TraceRecorder::on_tr(const EdmaTrRecord& r) {
    // A TR is recorded whole or not at all: one that ends after the window is left out.
    if (!in_window(to_ps(r.end_time))) {
        if (r.channel < channel_fifo_.size() && channel_fifo_[r.channel] >= 0)
            pending_[static_cast<size_t>(channel_fifo_[r.channel])].samples.clear();
        return;
    }
    transfers_.push_back({r.channel, r.queue, to_ps(r.event_time), to_ps(r.start_time),
                          to_ps(r.end_time), r.bytes, r.final, r.error});
    if (r.channel < channel_fifo_.size() && channel_fifo_[r.channel] >= 0)
        flush_fill(static_cast<size_t>(channel_fifo_[r.channel]), true);
}

void TraceRecorder::finish(const std::vector<FrameResult>& frames) {
    if (finished_ || !enabled_)
        return;
    finished_ = true;
    board_.cpu().close_open_span();
    sync_contexts();  // a context that never ran still gets its track and running flag
    for (size_t f = 0; f < pending_.size(); ++f)
        flush_fill(f, false);
    data_.spans.assign(spans_.begin(), spans_.end());
    data_.transfers.assign(transfers_.begin(), transfers_.end());
    data_.fills.assign(fills_.begin(), fills_.end());
    spans_ = {};
    transfers_ = {};
    fills_ = {};
    data_.end_ps = std::min(now_ps(), window_end_ps_);
    for (const FrameResult& f : frames) {
        if (in_window(to_ps(f.end_time)))
            data_.frames.push_back(
                {f.index, to_ps(f.start_time), to_ps(f.end_time), f.ranging_ms, f.features});
    }
    for (const OwnershipInterval& o : firmware_.ownership()) {
        if (in_window(to_ps(o.begin)))
            data_.ownership.push_back(
                {o.camera, o.buffer, to_ps(o.begin), std::min(to_ps(o.end), window_end_ps_)});
    }
}

void TraceRecorder::write(const std::string& dir) const {
    const std::filesystem::path d(dir);
    if (!enabled_) {
        // Files of an earlier run in the same directory would pass for this run's.
        std::error_code ec;
        std::filesystem::remove(d / "timeline.json", ec);
        std::filesystem::remove(d / "waves.vcd", ec);
        return;
    }
    const auto write = [&](const char* name, void (*writer)(const TraceData&, const TextSink&)) {
        AtomicFileWriter file((d / name).string());
        writer(data_, [&file](std::string_view text) { file.write(text); });
        file.commit();
    };
    write("timeline.json", write_timeline_json);
    write("waves.vcd", write_waves_vcd);
}

}  // namespace dm642
