#include "tb/run/trace_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <set>

namespace dm642 {

namespace {

constexpr int kPid = 1;
// Thread ids: CPU contexts first (kCpuTid + context index), then the firmware's tracks, then
// the EDMA channels; counters are process-wide and carry tid 0.
constexpr unsigned kCpuTid = 1;
constexpr unsigned kFramesTid = 100;
constexpr unsigned kOwnershipTid = 101;  // + camera
constexpr unsigned kIrqTid = 110;
constexpr unsigned kEdmaTid = 200;  // + channel (64 = QDMA)
constexpr unsigned kQdmaChannel = 64;

// What the writers collect before handing it to their sink.
constexpr size_t kChunkBytes = size_t{1} << 20;

// `out += text` as into a std::string, passed on to the sink in chunks.
class ChunkedText {
public:
    explicit ChunkedText(const TextSink& sink) : sink_(sink) { buffer_.reserve(kChunkBytes); }
    ~ChunkedText() = default;
    ChunkedText(const ChunkedText&) = delete;
    ChunkedText& operator=(const ChunkedText&) = delete;
    ChunkedText& operator+=(std::string_view text) {
        buffer_ += text;
        if (buffer_.size() >= kChunkBytes)
            flush();
        return *this;
    }
    void flush() {
        if (!buffer_.empty())
            sink_(buffer_);
        buffer_.clear();
    }

private:
    const TextSink& sink_;
    std::string buffer_;
};

const char* const kComponentNames[3] = {"Y", "Cb", "Cr"};
const char* const kQueueNames[4] = {"urgent", "high", "medium", "low"};

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (u < 0x20) {
            out += fmt::format("\\u{:04x}", u);
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// Trace events are sorted by time for reading and diffing; `seq` keeps the recording order of
// events at the same time (a FIFO's peak before its trough).
// One timeline event by reference: its text is formatted only as it is written, so a long
// trace window does not hold a string per event (~180 bytes each) at once.
struct Event {
    enum class Source : uint8_t { kSpan, kFrame, kOwnership, kRace, kIrq, kTransfer, kFill };
    uint64_t t_ps;
    size_t seq;
    Source source;
    size_t index;  // into the source's list
};

std::string metadata(const char* what, unsigned tid, const std::string& arg_key,
                     const std::string& arg_value) {
    return fmt::format(R"({{"ph":"M","name":"{}","pid":{},"tid":{},"ts":0,"args":{{"{}":{}}}}})",
                       what, kPid, tid, arg_key, arg_value);
}

uint64_t round_ns(uint64_t ps) {
    return (ps + 500) / 1000;
}

// Begin and end are rounded to the nanosecond separately, so spans that touch or nest in
// picoseconds still touch or nest as printed.
std::string complete(const std::string& name, unsigned tid, uint64_t begin_ps, uint64_t end_ps,
                     const std::string& args) {
    const uint64_t b = round_ns(begin_ps);
    const uint64_t e_ns = std::max(b, round_ns(end_ps));
    std::string e =
        fmt::format(R"({{"ph":"X","name":{},"pid":{},"tid":{},"ts":{},"dur":{})", json_string(name),
                    kPid, tid, format_us(b * 1000), format_us((e_ns - b) * 1000));
    if (!args.empty())
        e += ",\"args\":{" + args + "}";
    return e + "}";
}

std::string instant(const std::string& name, unsigned tid, uint64_t t_ps, const std::string& args) {
    std::string e = fmt::format(R"({{"ph":"i","s":"t","name":{},"pid":{},"tid":{},"ts":{})",
                                json_string(name), kPid, tid, format_us(t_ps));
    if (!args.empty())
        e += ",\"args\":{" + args + "}";
    return e + "}";
}

std::string channel_track_name(unsigned channel, const std::vector<TraceData::Fifo>& fifos) {
    if (channel == kQdmaChannel)
        return "QDMA";
    for (const TraceData::Fifo& f : fifos) {
        if (f.channel == channel)
            return fmt::format("EDMA ch{} ({})", channel, fifo_label(f));
    }
    return fmt::format("EDMA ch{}", channel);
}

// --- VCD --------------------------------------------------------------------------------

std::string vcd_id(size_t index) {
    // Printable ASCII '!'..'~' (94 symbols), shortest first.
    std::string id;
    do {
        id += static_cast<char>('!' + index % 94);
        index /= 94;
    } while (index > 0);
    return id;
}

std::string vcd_name(const std::string& s) {
    std::string out;
    for (const char c : s) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
        out += ok ? c : '_';
    }
    return out.empty() ? "_" : out;
}

std::string vcd_binary(uint64_t value) {
    if (value == 0)
        return "0";
    std::string bits;
    for (; value > 0; value >>= 1)
        bits += (value & 1u) ? '1' : '0';
    std::reverse(bits.begin(), bits.end());
    return bits;
}

unsigned bits_for(uint64_t max_value) {
    unsigned w = 1;
    while (w < 64 && (max_value >> w) != 0)
        ++w;
    return w;
}

struct VcdVar {
    std::string scope;
    std::string name;
    bool event = false;
    unsigned width = 1;
};

struct VcdChange {
    uint64_t t_ps;
    size_t var;
    uint64_t value;
};

}  // namespace

std::string irq_event_name(unsigned event_id) {
    static const char* const kNames[32] = {
        "DSPINT",   "TINT0",    "TINT1",    "SDINTA",    "EXTINT4",   "EXTINT5", "EXTINT6",
        "EXTINT7",  "EDMA_INT", "EMUDTDMA", "EMURTDXRX", "EMURTDXTX", "XINT0",   "RINT0",
        "XINT1",    "RINT1",    "GPINT0",   "XINT2",     "RINT2",     "TINT2",   "SDINTB",
        "PCI_WAKE", "I2CINT0",  "I2CINT1",  "MACINT",    "VINT0",     "VINT1",   "VINT2",
        "AXINT0",   "ARINT0",   nullptr,    nullptr};
    if (event_id < 32 && kNames[event_id] != nullptr)
        return kNames[event_id];
    return fmt::format("EVT{}", event_id);
}

std::string fifo_label(const TraceData::Fifo& fifo) {
    return fmt::format("VP{} {}", fifo.port,
                       fifo.component < 3 ? kComponentNames[fifo.component] : "?");
}

std::string format_us(uint64_t ps) {
    const uint64_t ns = round_ns(ps);
    return fmt::format("{}.{:03}", ns / 1000, ns % 1000);
}

std::vector<TraceData::FillSample> decimate_fills(const std::vector<TraceData::FillSample>& fills,
                                                  size_t fifos, uint64_t window_ps) {
    if (window_ps == 0)
        return fills;
    std::vector<std::vector<TraceData::FillSample>> per_fifo(fifos);
    for (const auto& s : fills) {
        if (s.fifo < fifos)
            per_fifo[s.fifo].push_back(s);
    }
    std::vector<TraceData::FillSample> out;
    for (auto& samples : per_fifo) {
        std::stable_sort(samples.begin(), samples.end(),
                         [](const auto& a, const auto& b) { return a.t_ps < b.t_ps; });
        for (size_t i = 0; i < samples.size();) {
            const uint64_t window = samples[i].t_ps / window_ps;
            size_t lo = i, hi = i, j = i;
            for (; j < samples.size() && samples[j].t_ps / window_ps == window; ++j) {
                if (samples[j].level < samples[lo].level)
                    lo = j;
                if (samples[j].level > samples[hi].level)
                    hi = j;
            }
            out.push_back(samples[std::min(lo, hi)]);
            if (lo != hi)
                out.push_back(samples[std::max(lo, hi)]);
            i = j;
        }
    }
    return out;
}

void write_timeline_json(const TraceData& data, const TextSink& sink) {
    std::vector<std::string> meta;
    meta.push_back(metadata("process_name", 0, "name", json_string("DM642")));
    meta.push_back(metadata("process_sort_index", 0, "sort_index", "0"));
    auto thread = [&meta](unsigned tid, const std::string& name) {
        meta.push_back(metadata("thread_name", tid, "name", json_string(name)));
        meta.push_back(metadata("thread_sort_index", tid, "sort_index", std::to_string(tid)));
    };
    for (size_t i = 0; i < data.contexts.size(); ++i) {
        const TraceData::Context& c = data.contexts[i];
        thread(kCpuTid + static_cast<unsigned>(i), fmt::format("CPU {} {}", c.kind, c.name));
    }
    thread(kFramesTid, "frames (ranging)");
    std::set<unsigned> cameras;
    for (const auto& o : data.ownership)
        cameras.insert(o.camera);
    for (const auto& r : data.races)
        cameras.insert(r.camera);
    for (const unsigned cam : cameras)
        thread(kOwnershipTid + cam, fmt::format("buffers owned, camera {}", cam));
    if (!data.irqs.empty())
        thread(kIrqTid, "interrupt events");
    std::map<unsigned, unsigned> channels;  // channel -> queue of its first TR
    for (const auto& t : data.transfers)
        channels.emplace(t.channel, t.queue);
    for (const auto& [ch, queue] : channels) {
        thread(kEdmaTid + ch, fmt::format("{}, {} queue", channel_track_name(ch, data.fifos),
                                          queue < 4 ? kQueueNames[queue] : "?"));
    }

    std::vector<Event> events;
    // Every record of a list, by the member that places it in time.
    auto add_all = [&events](const auto& list, auto time_member, Event::Source source) {
        for (size_t i = 0; i < list.size(); ++i)
            events.push_back({list[i].*time_member, events.size(), source, i});
    };
    using S = Event::Source;
    add_all(data.spans, &TraceData::Span::begin_ps, S::kSpan);
    add_all(data.frames, &TraceData::Frame::begin_ps, S::kFrame);
    add_all(data.ownership, &TraceData::Ownership::begin_ps, S::kOwnership);
    add_all(data.races, &TraceData::Race::t_ps, S::kRace);
    add_all(data.irqs, &TraceData::IrqEdge::t_ps, S::kIrq);
    add_all(data.transfers, &TraceData::Transfer::start_ps, S::kTransfer);
    const std::vector<TraceData::FillSample> fills =
        decimate_fills(data.fills, data.fifos.size(), data.fill_window_ps);
    add_all(fills, &TraceData::FillSample::t_ps, S::kFill);
    auto text_of = [&data, &fills](const Event& e) -> std::string {
        switch (e.source) {
            case Event::Source::kSpan: {
                const auto& s = data.spans[e.index];
                const std::string& label = s.label < data.labels.size() ? data.labels[s.label] : "";
                const std::string& name = label.empty() && s.context < data.contexts.size()
                                              ? data.contexts[s.context].name
                                              : label;
                return complete(name, kCpuTid + s.context, s.begin_ps, s.end_ps, "");
            }
            case Event::Source::kFrame: {
                const auto& f = data.frames[e.index];
                return complete(
                    fmt::format("frame {}", f.index), kFramesTid, f.begin_ps, f.end_ps,
                    fmt::format(R"("ranging_ms":{:.6f},"features":{})", f.ranging_ms, f.features));
            }
            case Event::Source::kOwnership: {
                const auto& o = data.ownership[e.index];
                return complete(fmt::format("slot {}", o.buffer), kOwnershipTid + o.camera,
                                o.begin_ps, o.end_ps, "");
            }
            case Event::Source::kRace: {
                const auto& r = data.races[e.index];
                return instant(fmt::format("race: ch{} wrote slot {}", r.channel, r.buffer),
                               kOwnershipTid + r.camera, r.t_ps, "");
            }
            case Event::Source::kIrq: {
                const auto& i = data.irqs[e.index];
                return instant(irq_event_name(i.event_id), kIrqTid, i.t_ps, "");
            }
            case Event::Source::kTransfer: {
                const auto& t = data.transfers[e.index];
                const char* name = t.error ? "TR error" : t.final ? "TR final" : "TR";
                // Tens of thousands per run: the name and the time only (the TR size is the
                // capture plan's block size; an aborted TR says how far it got).
                return complete(name, kEdmaTid + t.channel, t.start_ps, t.end_ps,
                                t.error ? fmt::format(R"("bytes":{})", t.bytes) : "");
            }
            case Event::Source::kFill: {
                const auto& f = fills[e.index];
                return fmt::format(
                    R"({{"ph":"C","name":{},"pid":{},"tid":0,"ts":{},"args":{{"bytes":{}}}}})",
                    json_string(fifo_label(data.fifos[f.fifo]) + " fill"), kPid, format_us(f.t_ps),
                    f.level);
            }
        }
        return std::string();
    };
    std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
        return a.t_ps < b.t_ps || (a.t_ps == b.t_ps && a.seq < b.seq);
    });

    std::string capacities;
    for (const auto& f : data.fifos) {
        capacities += fmt::format("{}{}:{}", capacities.empty() ? "" : ",",
                                  json_string(fifo_label(f)), f.capacity);
    }
    ChunkedText out(sink);
    out += "{\"displayTimeUnit\":\"ns\",\n";
    out += fmt::format(
        R"("otherData":{{"generator":"dm642tb run","clock":"simulated time, us from t = 0",)"
        R"("end_us":{},"fill_window_us":{},"fifo_capacity_bytes":{{{}}}}},)",
        format_us(data.end_ps), format_us(data.fill_window_ps), capacities);
    out += "\n\"traceEvents\":[\n";
    bool first = true;
    auto line = [&out, &first](const std::string& e) {
        out += first ? "" : ",\n";
        out += e;
        first = false;
    };
    for (const auto& m : meta)
        line(m);
    for (const auto& e : events)
        line(text_of(e));
    out += "\n]}\n";
    out.flush();
}

void write_waves_vcd(const TraceData& data, const TextSink& sink) {
    std::vector<VcdVar> vars;
    std::vector<VcdChange> changes;

    // IRQ edges: the board's lines always, any other event that fired too.
    std::set<unsigned> lines(data.irq_lines.begin(), data.irq_lines.end());
    for (const auto& e : data.irqs)
        lines.insert(e.event_id);
    std::vector<size_t> irq_var(lines.empty() ? 0 : *lines.rbegin() + 1, 0);
    for (const unsigned id : lines) {
        irq_var[id] = vars.size();
        vars.push_back({"irq", vcd_name(irq_event_name(id)), true, 1});
    }
    const size_t ifr_var = vars.size();
    vars.push_back({"cpu", "ifr", false, 16});
    std::vector<size_t> ctx_var;
    std::set<std::string> used{"ifr"};
    for (const auto& c : data.contexts) {
        std::string name = vcd_name(c.name);
        for (unsigned k = 2; used.count(name) != 0; ++k)
            name = vcd_name(c.name) + "_" + std::to_string(k);
        used.insert(name);
        ctx_var.push_back(vars.size());
        vars.push_back({"cpu", name, false, 1});
    }
    uint64_t max_level = 1;
    for (const auto& f : data.fifos)
        max_level = std::max<uint64_t>(max_level, f.capacity);
    for (const auto& s : data.fills)
        max_level = std::max<uint64_t>(max_level, s.level);
    const unsigned level_bits = bits_for(max_level);
    std::vector<size_t> fifo_var;
    for (const auto& f : data.fifos) {
        fifo_var.push_back(vars.size());
        vars.push_back(
            {fmt::format("vp{}", f.port),
             fmt::format("{}_fill", f.component < 3 ? kComponentNames[f.component] : "x"), false,
             level_bits});
    }

    for (const auto& e : data.irqs)
        changes.push_back({e.t_ps, irq_var[e.event_id], 1});
    for (const auto& c : data.ifr)
        changes.push_back({c.t_ps, ifr_var, c.ifr & 0xFFFFu});
    // Spans in begin order, so a context relabelled at t (one span ends, the next begins)
    // records its 0 before its 1 at t and stays 1.
    std::vector<TraceData::Span> spans = data.spans;
    std::stable_sort(spans.begin(), spans.end(),
                     [](const auto& a, const auto& b) { return a.begin_ps < b.begin_ps; });
    for (const auto& s : spans) {
        if (s.context >= ctx_var.size())
            continue;
        changes.push_back({s.begin_ps, ctx_var[s.context], 1});
        changes.push_back({s.end_ps, ctx_var[s.context], 0});
    }
    for (const auto& s : data.fills) {
        if (s.fifo < fifo_var.size())
            changes.push_back({s.t_ps, fifo_var[s.fifo], s.level});
    }
    std::stable_sort(changes.begin(), changes.end(),
                     [](const VcdChange& a, const VcdChange& b) { return a.t_ps < b.t_ps; });

    ChunkedText out(sink);
    out += "$version dm642tb run $end\n";
    out +=
        "$comment simulated time from t = 0: IRQ edges (event), IFR, CPU context running "
        "flags, video port FIFO levels (bytes) $end\n";
    out += "$timescale 1ps $end\n";
    out += "$scope module dm642 $end\n";
    std::string scope;
    for (size_t i = 0; i < vars.size(); ++i) {
        const VcdVar& v = vars[i];
        if (v.scope != scope) {
            if (!scope.empty())
                out += "$upscope $end\n";
            out += "$scope module " + v.scope + " $end\n";
            scope = v.scope;
        }
        out += fmt::format("$var {} {} {} {} $end\n", v.event ? "event" : "wire", v.width,
                           vcd_id(i), v.name);
    }
    if (!scope.empty())
        out += "$upscope $end\n";
    out += "$upscope $end\n$enddefinitions $end\n";

    std::vector<uint64_t> current(vars.size(), 0);
    auto value_text = [&vars](size_t var, uint64_t value) {
        if (vars[var].width == 1)
            return fmt::format("{}{}\n", value != 0 ? 1 : 0, vcd_id(var));
        return fmt::format("b{} {}\n", vcd_binary(value), vcd_id(var));
    };
    out += "#0\n$dumpvars\n";
    for (size_t i = 0; i < vars.size(); ++i) {
        if (!vars[i].event)
            out += value_text(i, 0);
    }
    out += "$end\n";

    uint64_t written_t = 0;
    std::vector<uint64_t> last(vars.size(), 0);
    std::vector<char> touched(vars.size(), 0);
    std::vector<size_t> order;
    for (size_t i = 0; i < changes.size();) {
        const uint64_t t = changes[i].t_ps;
        order.clear();
        for (; i < changes.size() && changes[i].t_ps == t; ++i) {
            const VcdChange& c = changes[i];
            if (!touched[c.var]) {
                touched[c.var] = 1;
                order.push_back(c.var);
            }
            last[c.var] = c.value;
        }
        std::sort(order.begin(), order.end());
        std::string group;
        for (const size_t var : order) {
            touched[var] = 0;
            if (vars[var].event) {
                group += fmt::format("1{}\n", vcd_id(var));
            } else if (last[var] != current[var]) {
                current[var] = last[var];
                group += value_text(var, last[var]);
            }
        }
        if (group.empty())
            continue;
        if (t != written_t) {
            out += fmt::format("#{}\n", t);
            written_t = t;
        }
        out += group;
    }
    if (data.end_ps > written_t)
        out += fmt::format("#{}\n", data.end_ps);
    out.flush();
}

namespace {

std::string whole_text(void (*writer)(const TraceData&, const TextSink&), const TraceData& data) {
    std::string text;
    writer(data, [&text](std::string_view piece) { text += piece; });
    return text;
}

}  // namespace

std::string make_timeline_json(const TraceData& data) {
    return whole_text(write_timeline_json, data);
}

std::string make_waves_vcd(const TraceData& data) {
    return whole_text(write_waves_vcd, data);
}

}  // namespace dm642
