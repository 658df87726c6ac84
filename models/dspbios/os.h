// DSP/BIOS layer on the C64x core model: HWI (CPU interrupts 4-15), SWI (run to completion),
// TSK (priorities 1-15, may block), the idle loop, SEM, MBX and CLK. Firmware is C++ written
// against TaskContext; every thread body gets one and spends CPU time only through
// consume()/stall(), so it can be preempted as on the DSP (priority HWI > SWI > TSK > IDL).
// Kernel overheads (interrupt entry/exit, context switch, SWI post, SEM calls, the CLK tick)
// are charged as documented cycle parameters (docs/models/dspbios.md).
#pragma once

#include <systemc>

#include <cstdint>
#include <deque>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "models/c64x/core.h"
#include "models/timer/timer.h"

namespace dm642 {

class Config;
class Os;
class TaskContext;
class Task;

using ThreadBody = std::function<void(TaskContext&)>;

// SYS_FOREVER: wait without a timeout. Timeouts are in CLK ticks (CLK_getltime units).
constexpr uint32_t kForever = 0xFFFFFFFFu;

struct OsParams {
    uint64_t hwi_entry_cycles = 60;
    uint64_t hwi_exit_cycles = 50;
    uint64_t swi_post_cycles = 40;
    uint64_t swi_run_cycles = 90;
    uint64_t tsk_switch_cycles = 220;
    uint64_t sem_cycles = 50;
    uint64_t clk_hwi_cycles = 120;
    uint32_t clk_prd_us = 1000;     // CLK tick period (DSP/BIOS default 1 ms)
    unsigned clk_cpu_int = 14;      // TINT0 reaches INT14 with the reset MUXH (csl_irqhal.h)
    size_t stack_bytes = 1u << 20;  // host stack of each firmware thread (kernels run natively)

    // dspbios.* rows of the platform parameter table.
    static OsParams from_config(const Config& config);
};

// Common part of HWI, SWI and TSK objects.
class Thread {
public:
    virtual ~Thread() = default;
    const std::string& name() const { return exec_.name(); }
    ContextKind kind() const { return exec_.kind(); }
    const ContextStats& stats() const { return exec_.stats(); }
    ExecContext& exec() { return exec_; }
    uint64_t runs() const { return runs_; }  // completed activations (HWI/SWI) or 1 (TSK)

protected:
    Thread(Os& os, ExecContext& exec, ThreadBody body);
    friend class Os;
    friend class TaskContext;
    Os& os_;
    ExecContext& exec_;
    ThreadBody body_;
    std::unique_ptr<TaskContext> ctx_;
    uint64_t runs_ = 0;
};

class Hwi : public Thread {
public:
    unsigned cpu_int() const { return cpu_int_; }

private:
    friend class Os;
    Hwi(Os& os, ExecContext& exec, ThreadBody body, unsigned cpu_int)
        : Thread(os, exec, std::move(body)), cpu_int_(cpu_int) {}
    unsigned cpu_int_;
};

class Swi : public Thread {
public:
    int priority() const { return priority_; }
    uint64_t posts() const { return posts_; }

private:
    friend class Os;
    friend class TaskContext;
    Swi(Os& os, ExecContext& exec, ThreadBody body, int priority)
        : Thread(os, exec, std::move(body)), priority_(priority) {}
    int priority_;
    uint64_t pending_ = 0;
    uint64_t posts_ = 0;
};

class Semaphore {
public:
    const std::string& name() const { return name_; }
    uint32_t count() const { return count_; }
    size_t waiting() const { return waiters_.size(); }

private:
    friend class Os;
    friend class TaskContext;
    friend class Mailbox;
    Semaphore(std::string name, uint32_t count) : name_(std::move(name)), count_(count) {}
    std::string name_;
    uint32_t count_;
    std::deque<Task*> waiters_;
};

class Task : public Thread {
public:
    int priority() const { return priority_; }
    bool finished() const { return finished_; }
    uint64_t timeouts() const { return timeouts_; }

private:
    friend class Os;
    friend class TaskContext;
    Task(Os& os, ExecContext& exec, ThreadBody body, int priority)
        : Thread(os, exec, std::move(body)), priority_(priority) {}
    int priority_;
    bool finished_ = false;
    bool timed_out_ = false;
    Semaphore* pending_on_ = nullptr;  // nullptr while sleeping or running
    bool timer_armed_ = false;
    std::multimap<uint64_t, Task*>::iterator timer_;
    uint64_t timeouts_ = 0;
};

// Fixed-size messages in a bounded queue (MBX_create(msgsize, mbxlength)).
class Mailbox {
public:
    const std::string& name() const { return name_; }
    size_t message_bytes() const { return message_bytes_; }
    size_t capacity() const { return capacity_; }
    size_t count() const { return messages_.size(); }

private:
    friend class Os;
    friend class TaskContext;
    Mailbox(std::string name, size_t message_bytes, size_t capacity)
        : name_(std::move(name)),
          message_bytes_(message_bytes),
          capacity_(capacity),
          free_(name_ + ".free", static_cast<uint32_t>(capacity)),
          full_(name_ + ".full", 0) {}
    std::string name_;
    size_t message_bytes_;
    size_t capacity_;
    Semaphore free_;
    Semaphore full_;
    std::deque<std::vector<uint8_t>> messages_;
};

// The firmware's view of the OS and the CPU from inside one thread. Calls that block (pend
// with a timeout, sleep, yield) are only legal in a TSK; misuse throws std::logic_error.
class TaskContext {
public:
    // CPU time: `cycles` instruction cycles / memory stall cycles, preemptible.
    void consume(uint64_t cycles);
    void stall(uint64_t cycles);
    void consume(uint64_t cpu_cycles, uint64_t stall_cycles);  // CPU, then stall
    // The parts back to back in one preemptible wait (C64xCore::consume of parts).
    void consume(std::initializer_list<CycleSpan> parts);

    // SEM_pend / SEM_post. sem_pend returns false on timeout (or when the count is 0 and
    // timeout is 0).
    bool sem_pend(Semaphore& sem, uint32_t timeout_ticks = kForever);
    void sem_post(Semaphore& sem);
    // MBX_post / MBX_pend; `message` points to mbx.message_bytes() bytes.
    bool mbx_post(Mailbox& mbx, const void* message, uint32_t timeout_ticks = kForever);
    bool mbx_pend(Mailbox& mbx, void* message, uint32_t timeout_ticks = kForever);
    void swi_post(Swi& swi);
    void sleep(uint32_t ticks);  // TSK_sleep
    void yield();                // TSK_yield

    // HWI_disable / HWI_restore (CSR.GIE).
    bool hwi_disable();
    void hwi_restore(bool enabled);

    // CLK: timer counter increments (CPU/8), CLK ticks, increments per ms, PRD.
    uint32_t clk_gethtime() const;
    uint32_t clk_getltime() const;
    uint32_t clk_countspms() const;
    uint32_t clk_getprd() const;

    // Memory through the core's bus socket (stalls charged to this thread).
    uint32_t read32(uint64_t address, tlm::tlm_response_status* status = nullptr);
    tlm::tlm_response_status write32(uint64_t address, uint32_t value);
    tlm::tlm_response_status transport(tlm::tlm_command cmd, uint64_t address, void* data,
                                       unsigned length);
    uint8_t* dmi_pointer(uint64_t address, uint64_t length, bool for_write);

    // Labels the following work in the CPU timeline (e.g. "sobel"); "" clears the label.
    void set_activity(const std::string& activity);

    sc_core::sc_time now() const { return sc_core::sc_time_stamp(); }
    const std::string& name() const { return thread_.name(); }
    ContextKind kind() const { return thread_.kind(); }
    Thread& thread() { return thread_; }
    Os& os() { return os_; }

private:
    friend class Thread;
    friend class Os;
    TaskContext(Os& os, Thread& thread) : os_(os), thread_(thread) {}
    void overhead(uint64_t cycles);
    Task& require_task(const char* call);
    void wait_cpu();
    Os& os_;
    Thread& thread_;
};

class Os : public sc_core::sc_module {
public:
    // `clk_timer` is the timer the CLK module owns (Timer 0 in DSP/BIOS); the board routes
    // its TINT to CPU interrupt params.clk_cpu_int. The OS starts at time 0: it programs the
    // timer, enables the bound interrupts (IER, NMIE, GIE) and readies every task.
    Os(sc_core::sc_module_name name, C64xCore& core, Timer& clk_timer, OsParams params = {});

    Task& create_task(const std::string& name, int priority, ThreadBody body);  // 1..15
    Swi& create_swi(const std::string& name, int priority, ThreadBody body);    // 0..14
    // HWI bound to CPU interrupt 4..15 (or 1, the NMI); enables its IER bit.
    Hwi& bind_hwi(unsigned cpu_int, const std::string& name, ThreadBody body);
    Hwi& bind_hwi(unsigned cpu_int, ThreadBody body) {
        return bind_hwi(cpu_int, "hwi" + std::to_string(cpu_int), std::move(body));
    }
    Semaphore& create_semaphore(const std::string& name, uint32_t initial_count = 0);
    Mailbox& create_mailbox(const std::string& name, size_t message_bytes, size_t capacity);
    // Functions run by the CLK HWI on every tick (DSP/BIOS CLK objects).
    void add_clk_function(ThreadBody fn) { clk_functions_.push_back(std::move(fn)); }

    C64xCore& core() { return core_; }
    Timer& clk_timer() { return clk_timer_; }
    const OsParams& params() const { return params_; }
    uint32_t ltime() const { return ltime_; }
    uint32_t htime() const;
    uint32_t countspms() const { return countspms_; }
    uint32_t clk_period() const { return clk_prd_; }
    const std::vector<std::unique_ptr<Thread>>& threads() const { return threads_; }
    Hwi& clk_hwi() { return *clk_hwi_; }
    uint64_t task_switches() const { return task_switches_; }

private:
    friend class TaskContext;
    void start();
    void spawn(Thread& thread);
    void run_task(Task& task);
    void run_swi(Swi& swi);
    void run_hwi(Hwi& hwi);
    void clk_tick(TaskContext& ctx);
    void arm_timeout(Task& task, uint32_t ticks);
    void disarm_timeout(Task& task);
    uint64_t dispatch_cost(ExecContext& incoming);

    C64xCore& core_;
    Timer& clk_timer_;
    OsParams params_;
    uint32_t countspms_;
    uint32_t clk_prd_;
    bool started_ = false;
    uint32_t ltime_ = 0;
    std::vector<std::unique_ptr<Thread>> threads_;
    std::vector<std::unique_ptr<Semaphore>> semaphores_;
    std::vector<std::unique_ptr<Mailbox>> mailboxes_;
    std::vector<ThreadBody> clk_functions_;
    std::multimap<uint64_t, Task*> timeouts_;  // expiry tick -> waiting task
    Hwi* clk_hwi_ = nullptr;
    ExecContext* last_task_ = nullptr;
    uint64_t idle_entries_seen_ = 0;
    uint64_t task_switches_ = 0;
};

}  // namespace dm642
