#include "models/dspbios/os.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "models/core/params.h"

namespace dm642 {

namespace {
// Core priority bands: every HWI outranks every SWI, every SWI every TSK (SPRU423 Fig. 4-1).
// Among HWIs the lower CPU interrupt number wins (INT4 highest); the NMI outranks them all.
constexpr int kTaskBand = 100;
constexpr int kSwiBand = 1000;
constexpr int kHwiBand = 2000;
constexpr int kNmiPriority = 3000;
}  // namespace

OsParams OsParams::from_config(const Config& config) {
    OsParams p;
    p.hwi_entry_cycles = static_cast<uint64_t>(config.get_int("dspbios.hwi_entry_cycles"));
    p.hwi_exit_cycles = static_cast<uint64_t>(config.get_int("dspbios.hwi_exit_cycles"));
    p.swi_post_cycles = static_cast<uint64_t>(config.get_int("dspbios.swi_post_cycles"));
    p.swi_run_cycles = static_cast<uint64_t>(config.get_int("dspbios.swi_run_cycles"));
    p.tsk_switch_cycles = static_cast<uint64_t>(config.get_int("dspbios.tsk_switch_cycles"));
    p.sem_cycles = static_cast<uint64_t>(config.get_int("dspbios.sem_cycles"));
    p.clk_hwi_cycles = static_cast<uint64_t>(config.get_int("dspbios.clk_hwi_cycles"));
    p.clk_prd_us = static_cast<uint32_t>(config.get_int("dspbios.clk_prd_us"));
    return p;
}

Thread::Thread(Os& os, ExecContext& exec, ThreadBody body)
    : os_(os), exec_(exec), body_(std::move(body)), ctx_(new TaskContext(os, *this)) {}

// --- TaskContext ------------------------------------------------------------------------

void TaskContext::wait_cpu() {
    os_.core_.wait_dispatch(thread_.exec_);
}

void TaskContext::consume(uint64_t cycles) {
    os_.core_.consume(thread_.exec_, cycles, CycleKind::kCpu);
}

void TaskContext::stall(uint64_t cycles) {
    os_.core_.consume(thread_.exec_, cycles, CycleKind::kStall);
}

void TaskContext::consume(uint64_t cpu_cycles, uint64_t stall_cycles) {
    consume({CycleSpan{cpu_cycles, CycleKind::kCpu}, CycleSpan{stall_cycles, CycleKind::kStall}});
}

void TaskContext::consume(std::initializer_list<CycleSpan> parts) {
    os_.core_.consume(thread_.exec_, parts);
}

void TaskContext::overhead(uint64_t cycles) {
    os_.core_.consume(thread_.exec_, cycles, CycleKind::kOverhead);
}

Task& TaskContext::require_task(const char* call) {
    if (thread_.kind() != ContextKind::kTask) {
        throw std::logic_error(thread_.name() + ": " + call +
                               " may block and is only legal in a TSK");
    }
    return static_cast<Task&>(thread_);
}

bool TaskContext::sem_pend(Semaphore& sem, uint32_t timeout_ticks) {
    overhead(os_.params_.sem_cycles);
    if (sem.count_ > 0) {
        --sem.count_;
        return true;
    }
    if (timeout_ticks == 0)
        return false;
    Task& task = require_task("SEM_pend with a timeout");
    task.timed_out_ = false;
    task.pending_on_ = &sem;
    sem.waiters_.push_back(&task);
    if (timeout_ticks != kForever)
        os_.arm_timeout(task, timeout_ticks);
    os_.core_.block(task.exec_);
    wait_cpu();
    return !task.timed_out_;
}

void TaskContext::sem_post(Semaphore& sem) {
    overhead(os_.params_.sem_cycles);
    if (sem.waiters_.empty()) {
        ++sem.count_;
    } else {
        Task* task = sem.waiters_.front();
        sem.waiters_.pop_front();
        task->pending_on_ = nullptr;
        os_.disarm_timeout(*task);
        os_.core_.make_ready(task->exec_);
    }
    // A task readied above that outranks the caller runs before SEM_post returns.
    wait_cpu();
}

bool TaskContext::mbx_post(Mailbox& mbx, const void* message, uint32_t timeout_ticks) {
    if (!sem_pend(mbx.free_, timeout_ticks))
        return false;
    const auto* bytes = static_cast<const uint8_t*>(message);
    mbx.messages_.emplace_back(bytes, bytes + mbx.message_bytes_);
    sem_post(mbx.full_);
    return true;
}

bool TaskContext::mbx_pend(Mailbox& mbx, void* message, uint32_t timeout_ticks) {
    if (!sem_pend(mbx.full_, timeout_ticks))
        return false;
    std::memcpy(message, mbx.messages_.front().data(), mbx.message_bytes_);
    mbx.messages_.pop_front();
    sem_post(mbx.free_);
    return true;
}

void TaskContext::swi_post(Swi& swi) {
    overhead(os_.params_.swi_post_cycles);
    ++swi.pending_;
    ++swi.posts_;
    os_.core_.make_ready(swi.exec_);
    wait_cpu();
}

void TaskContext::sleep(uint32_t ticks) {
    Task& task = require_task("TSK_sleep");
    wait_cpu();
    if (ticks == 0)
        return;
    task.pending_on_ = nullptr;
    os_.arm_timeout(task, ticks);
    os_.core_.block(task.exec_);
    wait_cpu();
}

void TaskContext::yield() {
    Task& task = require_task("TSK_yield");
    wait_cpu();
    os_.core_.requeue(task.exec_);
    wait_cpu();
}

bool TaskContext::hwi_disable() {
    wait_cpu();
    const bool old = os_.core_.gie();
    os_.core_.set_gie(false);
    return old;
}

void TaskContext::hwi_restore(bool enabled) {
    wait_cpu();
    os_.core_.set_gie(enabled);
}

void TaskContext::set_activity(const std::string& activity) {
    os_.core_.set_activity(thread_.exec_, activity);
}

uint32_t TaskContext::clk_gethtime() const {
    return os_.htime();
}
uint32_t TaskContext::clk_getltime() const {
    return os_.ltime();
}
uint32_t TaskContext::clk_countspms() const {
    return os_.countspms();
}
uint32_t TaskContext::clk_getprd() const {
    return os_.clk_period();
}

uint32_t TaskContext::read32(uint64_t address, tlm::tlm_response_status* status) {
    uint32_t value = 0;
    const tlm::tlm_response_status st =
        os_.core_.transport(thread_.exec_, tlm::TLM_READ_COMMAND, address, &value, 4);
    if (status != nullptr)
        *status = st;
    return value;
}

tlm::tlm_response_status TaskContext::write32(uint64_t address, uint32_t value) {
    return os_.core_.transport(thread_.exec_, tlm::TLM_WRITE_COMMAND, address, &value, 4);
}

tlm::tlm_response_status TaskContext::transport(tlm::tlm_command cmd, uint64_t address, void* data,
                                                unsigned length) {
    return os_.core_.transport(thread_.exec_, cmd, address, data, length);
}

uint8_t* TaskContext::dmi_pointer(uint64_t address, uint64_t length, bool for_write) {
    return os_.core_.dmi_pointer(address, length, for_write);
}

// --- Os ---------------------------------------------------------------------------------

Os::Os(sc_core::sc_module_name name, C64xCore& core, Timer& clk_timer, OsParams params)
    : sc_core::sc_module(name), core_(core), clk_timer_(clk_timer), params_(params) {
    const uint64_t timer_hz = core.clock().frequency_hz() / Timer::kCpuCyclesPerTick;
    countspms_ = static_cast<uint32_t>(timer_hz / 1000);
    clk_prd_ = static_cast<uint32_t>(timer_hz * params_.clk_prd_us / 1000000);
    if (clk_prd_ == 0)
        throw std::invalid_argument(std::string(this->name()) + ": CLK period is 0");
    core_.set_dispatch_cost([this](ExecContext& incoming) { return dispatch_cost(incoming); });
    clk_hwi_ = &bind_hwi(params_.clk_cpu_int, "CLK", [this](TaskContext& ctx) { clk_tick(ctx); });
    SC_HAS_PROCESS(Os);
    SC_METHOD(start);  // once, at time 0: BIOS_start
}

void Os::start() {
    if (started_)
        return;
    started_ = true;
    clk_timer_.debug_write32(Timer::kPrdOffset, clk_prd_);
    clk_timer_.debug_write32(Timer::kCtlOffset, timer_ctl::bit(timer_ctl::kClksrc) |
                                                    timer_ctl::bit(timer_ctl::kHld) |
                                                    timer_ctl::bit(timer_ctl::kGo));
    uint32_t ier = 1u << 1;  // NMIE: needed for any maskable interrupt
    for (auto& t : threads_) {
        if (t->kind() == ContextKind::kHwi)
            ier |= 1u << static_cast<Hwi&>(*t).cpu_int();
    }
    core_.set_ier(core_.ier() | ier);
    core_.set_gie(true);
    for (auto& t : threads_) {
        if (t->kind() == ContextKind::kTask)
            core_.make_ready(t->exec());
    }
}

void Os::spawn(Thread& thread) {
    sc_core::sc_spawn_options options;
    options.set_stack_size(static_cast<int>(params_.stack_bytes));
    const char* prefix = "hwi";
    if (thread.kind() == ContextKind::kSwi)
        prefix = "swi";
    if (thread.kind() == ContextKind::kTask)
        prefix = "tsk";
    Thread* t = &thread;
    sc_core::sc_spawn(
        [this, t]() {
            switch (t->kind()) {
                case ContextKind::kTask:
                    run_task(static_cast<Task&>(*t));
                    break;
                case ContextKind::kSwi:
                    run_swi(static_cast<Swi&>(*t));
                    break;
                case ContextKind::kHwi:
                    run_hwi(static_cast<Hwi&>(*t));
                    break;
            }
        },
        sc_core::sc_gen_unique_name(prefix), &options);
}

Task& Os::create_task(const std::string& name, int priority, ThreadBody body) {
    if (priority < 1 || priority > 15) {
        throw std::invalid_argument(name + ": TSK priority must be 1..15");
    }
    ExecContext& exec = core_.create_context(name, kTaskBand + priority, ContextKind::kTask);
    auto* task = new Task(*this, exec, std::move(body), priority);
    threads_.emplace_back(task);
    spawn(*task);
    if (started_)
        core_.make_ready(exec);
    return *task;
}

Swi& Os::create_swi(const std::string& name, int priority, ThreadBody body) {
    if (priority < 0 || priority > 14) {
        throw std::invalid_argument(name + ": SWI priority must be 0..14");
    }
    ExecContext& exec = core_.create_context(name, kSwiBand + priority, ContextKind::kSwi);
    auto* swi = new Swi(*this, exec, std::move(body), priority);
    threads_.emplace_back(swi);
    spawn(*swi);
    return *swi;
}

Hwi& Os::bind_hwi(unsigned cpu_int, const std::string& name, ThreadBody body) {
    if (cpu_int != 1 && (cpu_int < 4 || cpu_int > 15)) {
        throw std::invalid_argument(name + ": HWI must use CPU interrupt 1 (NMI) or 4..15");
    }
    for (auto& t : threads_) {
        if (t->kind() == ContextKind::kHwi && static_cast<Hwi&>(*t).cpu_int() == cpu_int) {
            throw std::invalid_argument(name + ": CPU interrupt " + std::to_string(cpu_int) +
                                        " already has HWI " + t->name());
        }
    }
    const int priority = cpu_int == 1 ? kNmiPriority : kHwiBand + static_cast<int>(16 - cpu_int);
    ExecContext& exec = core_.create_context(name, priority, ContextKind::kHwi);
    auto* hwi = new Hwi(*this, exec, std::move(body), cpu_int);
    threads_.emplace_back(hwi);
    core_.bind_interrupt(cpu_int, exec);
    spawn(*hwi);
    if (started_)
        core_.set_ier(core_.ier() | (1u << cpu_int));
    return *hwi;
}

Semaphore& Os::create_semaphore(const std::string& name, uint32_t initial_count) {
    semaphores_.emplace_back(new Semaphore(name, initial_count));
    return *semaphores_.back();
}

Mailbox& Os::create_mailbox(const std::string& name, size_t message_bytes, size_t capacity) {
    if (message_bytes == 0 || capacity == 0) {
        throw std::invalid_argument(name + ": MBX needs a message size and a length above 0");
    }
    mailboxes_.emplace_back(new Mailbox(name, message_bytes, capacity));
    return *mailboxes_.back();
}

void Os::run_task(Task& task) {
    core_.wait_dispatch(task.exec_);
    task.body_(*task.ctx_);
    task.finished_ = true;
    task.runs_ = 1;
    core_.block(task.exec_);  // TSK_exit
}

void Os::run_swi(Swi& swi) {
    for (;;) {
        core_.wait_dispatch(swi.exec_);
        while (swi.pending_ > 0) {
            --swi.pending_;
            core_.consume(swi.exec_, params_.swi_run_cycles, CycleKind::kOverhead);
            swi.body_(*swi.ctx_);
            ++swi.runs_;
        }
        core_.block(swi.exec_);
    }
}

void Os::run_hwi(Hwi& hwi) {
    for (;;) {
        core_.wait_dispatch(hwi.exec_);
        core_.consume(hwi.exec_, params_.hwi_entry_cycles, CycleKind::kOverhead);
        hwi.body_(*hwi.ctx_);
        core_.consume(hwi.exec_, params_.hwi_exit_cycles, CycleKind::kOverhead);
        ++hwi.runs_;
        core_.end_interrupt(hwi.exec_);
    }
}

void Os::clk_tick(TaskContext& ctx) {
    ++ltime_;
    ctx.overhead(params_.clk_hwi_cycles);
    // Timeouts expire on the tick that reaches them (DSP/BIOS counts timeouts in CLK ticks).
    while (!timeouts_.empty() && timeouts_.begin()->first <= ltime_) {
        Task* task = timeouts_.begin()->second;
        timeouts_.erase(timeouts_.begin());
        task->timer_armed_ = false;
        if (task->pending_on_ != nullptr) {
            auto& waiters = task->pending_on_->waiters_;
            waiters.erase(std::remove(waiters.begin(), waiters.end(), task), waiters.end());
            task->pending_on_ = nullptr;
            task->timed_out_ = true;
            ++task->timeouts_;
        }
        core_.make_ready(task->exec_);
    }
    for (auto& fn : clk_functions_)
        fn(ctx);
}

void Os::arm_timeout(Task& task, uint32_t ticks) {
    disarm_timeout(task);
    task.timer_ = timeouts_.emplace(static_cast<uint64_t>(ltime_) + ticks, &task);
    task.timer_armed_ = true;
}

void Os::disarm_timeout(Task& task) {
    if (!task.timer_armed_)
        return;
    timeouts_.erase(task.timer_);
    task.timer_armed_ = false;
}

uint32_t Os::htime() const {
    uint64_t periods = clk_timer_.period_interrupts();
    // At the instant of a TINT whose method has not run yet CNT already reads 0.
    if (clk_timer_.counting() && clk_timer_.next_interrupt_time() == sc_core::sc_time_stamp() &&
        sc_core::sc_time_stamp() > sc_core::SC_ZERO_TIME) {
        ++periods;
    }
    return static_cast<uint32_t>(periods * clk_prd_ + clk_timer_.counter());
}

uint64_t Os::dispatch_cost(ExecContext& incoming) {
    if (incoming.kind() != ContextKind::kTask)
        return 0;
    const bool from_idle = core_.idle_entries() != idle_entries_seen_;
    idle_entries_seen_ = core_.idle_entries();
    if (last_task_ == &incoming && !from_idle)
        return 0;
    last_task_ = &incoming;
    ++task_switches_;
    return params_.tsk_switch_cycles;
}

}  // namespace dm642
