// C64x core execution model. Firmware is C++ running in SystemC threads, one per firmware
// thread (DSP/BIOS HWI, SWI or TSK; see models/dspbios). Each thread is an ExecContext with a
// priority; exactly one context owns the CPU at a time, the highest-priority ready one. A
// context spends CPU time only through consume(): the wait is for the whole remaining cycle
// count and ends early only when the context is preempted, so there is one SystemC event per
// dispatch, never one per cycle. The preempted context keeps its remaining cycles and resumes
// them when it owns the CPU again, so its finish time moves by exactly the cycles the
// preempting contexts consumed.
//
// The CPU-side interrupt registers (IFR, IER, ISR, ICR, CSR.GIE, NMIE) live here, as they are
// CPU control registers on the chip; the interrupt selector (models/intc) raises them.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <systemc>
#include <tlm>

#include <cstdint>
#include <deque>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "models/core/clock.h"
#include "models/intc/interrupt_selector.h"

namespace dm642 {

enum class ContextKind : uint8_t { kHwi, kSwi, kTask };

// What a consumed cycle was spent on; reported separately (DESIGN.md 4: CPU vs stall).
enum class CycleKind : uint8_t {
    kCpu,       // instructions of the firmware (cost model cycles)
    kStall,     // memory stalls: bus access delays, modelled cache misses
    kOverhead,  // kernel overheads: interrupt entry/exit, context switches, SEM/SWI calls
};

// A stretch of cycles of one kind; consume() of several parts spends them back to back.
struct CycleSpan {
    uint64_t cycles = 0;
    CycleKind kind = CycleKind::kCpu;
};

struct ContextStats {
    uint64_t cpu_cycles = 0;
    uint64_t stall_cycles = 0;
    uint64_t overhead_cycles = 0;
    uint64_t preemptions = 0;  // times the context lost the CPU in the middle of a consume
    uint64_t dispatches = 0;   // times it was given the CPU
    sc_core::sc_time running_time = sc_core::SC_ZERO_TIME;  // time owning the CPU
    uint64_t total_cycles() const { return cpu_cycles + stall_cycles + overhead_cycles; }
};

class C64xCore;

class ExecContext {
public:
    const std::string& name() const { return name_; }
    int priority() const { return priority_; }
    ContextKind kind() const { return kind_; }
    bool ready() const { return ready_; }
    const ContextStats& stats() const { return stats_; }
    // What the context is doing (e.g. the kernel name), for timeline spans; "" = unnamed.
    const std::string& activity() const { return activity_; }

private:
    friend class C64xCore;
    ExecContext(std::string name, int priority, ContextKind kind)
        : name_(std::move(name)), priority_(priority), kind_(kind) {}

    std::string name_;
    int priority_;
    ContextKind kind_;
    bool ready_ = false;
    bool consuming_ = false;
    uint64_t ready_seq_ = 0;     // FIFO order among equal priorities
    sc_core::sc_event wake_;     // the context became the CPU owner
    sc_core::sc_event preempt_;  // the context lost the CPU while consuming
    sc_core::sc_time span_start_ = sc_core::SC_ZERO_TIME;
    std::string activity_;
    ContextStats stats_;
};

class C64xCore : public sc_core::sc_module, public CpuInterruptInput {
public:
    // Initiator socket to the system bus (optional: a core with nothing bound answers every
    // access with TLM_ADDRESS_ERROR_RESPONSE).
    tlm_utils::simple_initiator_socket_optional<C64xCore> out;

    C64xCore(sc_core::sc_module_name name, const ClockDomain& cpu_clock);

    const ClockDomain& clock() const { return cpu_clock_; }

    // --- Contexts and scheduling (used by the DSP/BIOS layer) ---------------------------
    // Higher `priority` wins; equal priorities run in the order they became ready.
    ExecContext& create_context(const std::string& name, int priority, ContextKind kind);
    // Makes `ctx` ready (e.g. a semaphore post); it preempts the owner if it ranks higher.
    void make_ready(ExecContext& ctx);
    // The calling context gives up readiness (blocks / completes). It keeps running until its
    // next wait_dispatch() or consume(), which then waits for the CPU.
    void block(ExecContext& ctx);
    // Moves a ready context behind the other ready contexts of its priority (TSK_yield).
    void requeue(ExecContext& ctx);
    // Called from ctx's own SystemC thread: returns once ctx owns the CPU.
    void wait_dispatch(ExecContext& ctx);
    // Spends `cycles` CPU cycles in ctx (preemptible). Must be called from ctx's thread.
    void consume(ExecContext& ctx, uint64_t cycles, CycleKind kind = CycleKind::kCpu);
    // Spends the parts back to back in one preemptible wait, each booked to its own kind:
    // the same simulated timing as one consume() per part (cycles are whole CPU cycles and
    // nothing runs in ctx between them), with one wait instead of one per part.
    void consume(ExecContext& ctx, std::initializer_list<CycleSpan> parts);
    ExecContext* current() const { return current_; }

    // Cycles charged when a context (re)gains the CPU, decided by the OS layer (DSP/BIOS
    // charges a TSK switch when the incoming task is not the one that ran last).
    using DispatchCost = std::function<uint64_t(ExecContext& incoming)>;
    void set_dispatch_cost(DispatchCost cost) { dispatch_cost_ = std::move(cost); }

    // Labels what ctx does from now on; if it owns the CPU, its current span is closed first
    // so every span carries one activity.
    void set_activity(ExecContext& ctx, const std::string& activity);

    // One call per contiguous span a context owned the CPU with one activity (timeline
    // writers); ctx.activity() is the span's label during the call.
    using SpanListener =
        std::function<void(const ExecContext&, const sc_core::sc_time&, const sc_core::sc_time&)>;
    // Several listeners may listen (timeline, waves, tests), called in the order added.
    void add_span_listener(SpanListener listener) {
        span_listeners_.push_back(std::move(listener));
    }
    // Replaces every listener with this one.
    void set_span_listener(SpanListener listener) {
        span_listeners_.clear();
        add_span_listener(std::move(listener));
    }
    // Closes the CPU owner's open span at now, so listeners see the work up to the end of a
    // run (a span is otherwise reported only when its owner loses the CPU or relabels).
    void close_open_span();

    // --- CPU interrupts -----------------------------------------------------------------
    // CpuInterruptInput: the selector latches IFR bit cpu_int (4..15).
    void raise_interrupt(unsigned cpu_int) override;
    // The NMI pin (IFR bit 1); taken when NMIE (IER bit 1) is set, even inside an ISR.
    void raise_nmi() { raise_interrupt(1); }
    // The context that services CPU interrupt cpu_int (1 = NMI, 4..15). When the interrupt is
    // taken the core makes it ready with GIE cleared (no nesting of maskable interrupts);
    // the handler calls end_interrupt() when its return-from-interrupt is done.
    void bind_interrupt(unsigned cpu_int, ExecContext& handler);
    void end_interrupt(ExecContext& handler);

    uint32_t ifr() const { return ifr_; }
    uint32_t ier() const { return ier_ | 1u; }  // bit 0 (reset) always reads 1
    void set_ier(uint32_t value);
    void write_isr(uint32_t mask);  // sets IFR bits 4..15 by software
    void write_icr(uint32_t mask);  // clears IFR bits 4..15
    bool gie() const { return gie_; }
    void set_gie(bool enable);
    bool in_interrupt() const { return in_isr_; }
    uint64_t interrupts_taken() const { return interrupts_taken_; }
    // Called with the new IFR value on every change (a latched edge, a taken interrupt, an
    // ISR/ICR write), at the time of the change; for the interrupt-flag waveform.
    using IfrObserver = std::function<void(uint32_t ifr)>;
    void add_ifr_observer(IfrObserver observer) { ifr_observers_.push_back(std::move(observer)); }

    // --- Memory --------------------------------------------------------------------------
    // b_transport on `out` from ctx's thread; the annotated delay is charged to ctx as stall
    // cycles (rounded up to whole CPU cycles).
    tlm::tlm_response_status transport(ExecContext& ctx, tlm::tlm_command cmd, uint64_t address,
                                       void* data, unsigned length);
    // Host pointer for [address, address + length) when the target grants DMI with the
    // needed access, else nullptr. Granted regions are cached until invalidated.
    uint8_t* dmi_pointer(uint64_t address, uint64_t length, bool for_write);

    // --- Accounting ----------------------------------------------------------------------
    const std::vector<std::unique_ptr<ExecContext>>& contexts() const { return contexts_; }
    // CPU cycles with no context owning the CPU (the DSP/BIOS idle loop), up to now.
    uint64_t idle_cycles() const;
    uint64_t busy_cycles() const { return busy_cycles_; }
    // Share of the CPU cycles so far spent by contexts (report.json cpu_load); 0 at t = 0.
    double load() const;
    // Times the CPU fell idle (no ready context); the OS charges a switch back from idle.
    uint64_t idle_entries() const { return idle_entries_; }

private:
    void reschedule();
    void switch_to(ExecContext* next);
    void close_span(ExecContext& ctx, const sc_core::sc_time& now);
    void try_take_interrupt();
    void invalidate_dmi(sc_dt::uint64 start, sc_dt::uint64 end);
    void account(ExecContext& ctx, uint64_t cycles, CycleKind kind);
    void set_ifr(uint32_t value);
    void notify_span(const ExecContext& ctx, const sc_core::sc_time& begin,
                     const sc_core::sc_time& end);

    const ClockDomain& cpu_clock_;
    std::vector<std::unique_ptr<ExecContext>> contexts_;
    ExecContext* current_ = nullptr;
    uint64_t seq_ = 0;
    DispatchCost dispatch_cost_;
    std::vector<SpanListener> span_listeners_;
    std::vector<IfrObserver> ifr_observers_;
    uint64_t busy_cycles_ = 0;
    uint64_t idle_entries_ = 0;

    uint32_t ifr_ = 0;
    uint32_t ier_ = 0;
    bool gie_ = false;
    bool in_isr_ = false;
    bool in_nmi_ = false;
    ExecContext* handlers_[16] = {};
    uint64_t interrupts_taken_ = 0;

    std::vector<tlm::tlm_dmi> dmi_regions_;
};

}  // namespace dm642
