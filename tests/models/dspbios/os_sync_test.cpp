// SEM counting and timeouts, MBX. One bench and one sc_start per TEST.
#include <gtest/gtest.h>

#include <cstring>

#include "tests/models/dspbios/bench.h"

namespace dm642 {
namespace {

using test::Bench;

TEST(OsSync, SemaphoreCountsPostsAndPollingPendsDoNotBlock) {
    Bench b;
    Semaphore& sem = b.os.create_semaphore("s", 2);
    std::vector<bool> first, second;
    uint32_t count_after_posts = 0;
    b.os.bind_hwi(4, "poster", [&](TaskContext& c) {
        for (int i = 0; i < 3; ++i)
            c.sem_post(sem);
    });
    b.os.create_task("t", 5, [&](TaskContext& c) {
        for (int i = 0; i < 3; ++i)
            first.push_back(c.sem_pend(sem, 0));
        c.sleep(2);  // the HWI posts three times meanwhile, nobody waiting
        count_after_posts = sem.count();
        for (int i = 0; i < 4; ++i)
            second.push_back(c.sem_pend(sem, 0));
    });
    b.pulse_at(b.cycle(100000), irq_event::kExtInt4);
    sc_core::sc_start(b.cycle(5 * Bench::kTickCycles));
    EXPECT_EQ(first, (std::vector<bool>{true, true, false}));
    EXPECT_EQ(count_after_posts, 3u);
    EXPECT_EQ(second, (std::vector<bool>{true, true, true, false}));
    EXPECT_EQ(sem.count(), 0u);
}

TEST(OsSync, PendTimesOutOnTheClkTickThatReachesTheTimeout) {
    Bench b;
    Semaphore& sem = b.os.create_semaphore("never", 0);
    bool ok = true;
    uint32_t ltime = 0;
    sc_core::sc_time returned;
    Task& task = b.os.create_task("t", 5, [&](TaskContext& c) {
        ok = c.sem_pend(sem, 5);
        returned = c.now();
        ltime = c.clk_getltime();
    });
    sc_core::sc_start(b.cycle(8 * Bench::kTickCycles));
    EXPECT_FALSE(ok);
    EXPECT_EQ(ltime, 5u);
    EXPECT_EQ(task.timeouts(), 1u);
    EXPECT_EQ(sem.waiting(), 0u);
    // Tick 5's HWI readies the task; it runs after the HWI returns, with a switch from idle.
    EXPECT_EQ(returned, b.cycle(5 * Bench::kTickCycles + b.clk_cost() + b.p.tsk_switch_cycles));
}

TEST(OsSync, PostBeforeTheTimeoutWakesAndDisarmsTheTimeout) {
    Bench b;
    Semaphore& sem = b.os.create_semaphore("s", 0);
    bool ok = false;
    uint32_t woke_ltime = 99, slept_from = 0, slept_to = 0;
    Task& task = b.os.create_task("t", 5, [&](TaskContext& c) {
        ok = c.sem_pend(sem, 10);
        woke_ltime = c.clk_getltime();
        slept_from = c.clk_getltime();
        c.sleep(20);  // a stale tick-10 timeout would end this sleep early
        slept_to = c.clk_getltime();
    });
    b.os.bind_hwi(4, "poster", [&](TaskContext& c) { c.sem_post(sem); });
    b.pulse_at(b.cycle(2 * Bench::kTickCycles + 300000), irq_event::kExtInt4);
    sc_core::sc_start(b.cycle(30 * Bench::kTickCycles));
    EXPECT_TRUE(ok);
    EXPECT_EQ(woke_ltime, 2u);
    EXPECT_EQ(slept_to, slept_from + 20);
    EXPECT_EQ(task.timeouts(), 0u);
}

TEST(OsSync, WaitersAreReleasedInFifoOrderOnePerPost) {
    Bench b;
    Semaphore& sem = b.os.create_semaphore("s", 0);
    for (const char* name : {"w1", "w2", "w3"}) {
        b.os.create_task(name, 6, [&b, &sem, name](TaskContext& c) {
            c.sem_pend(sem);
            b.log.push_back(name);
        });
    }
    b.os.create_task("poster", 2, [&](TaskContext& c) {
        c.sem_post(sem);
        c.sem_post(sem);
        b.log.push_back("poster");
    });
    sc_core::sc_start(b.cycle(100000));
    EXPECT_EQ(b.log, (std::vector<std::string>{"w1", "w2", "poster"}));
    EXPECT_EQ(sem.waiting(), 1u);
}

TEST(OsSync, MailboxBlocksTheProducerWhenFullAndKeepsMessageOrder) {
    Bench b;
    Mailbox& mbx = b.os.create_mailbox("m", sizeof(uint64_t), 2);
    std::vector<uint64_t> got;
    bool empty_poll = true, full_poll = true;
    b.os.create_task("producer", 6, [&](TaskContext& c) {
        uint64_t v = 0;
        empty_poll = c.mbx_pend(mbx, &v, 0);
        for (uint64_t k = 1; k <= 3; ++k) {
            v = 100 + k;
            c.mbx_post(mbx, &v);
            b.log.push_back("posted " + std::to_string(k));
        }
        v = 999;
        full_poll = c.mbx_post(mbx, &v, 0);  // full again: 102, 103
    });
    b.os.create_task("consumer", 4, [&](TaskContext& c) {
        b.log.push_back("consumer");
        for (int k = 0; k < 3; ++k) {
            uint64_t v = 0;
            c.mbx_pend(mbx, &v);
            got.push_back(v);
            b.log.push_back("got " + std::to_string(k + 1));
        }
    });
    sc_core::sc_start(b.cycle(100000));
    EXPECT_FALSE(empty_poll);
    EXPECT_FALSE(full_poll);
    EXPECT_EQ(got, (std::vector<uint64_t>{101, 102, 103}));
    EXPECT_EQ(b.log, (std::vector<std::string>{"posted 1", "posted 2", "consumer", "posted 3",
                                               "got 1", "got 2", "got 3"}));
    EXPECT_EQ(mbx.count(), 0u);
}

TEST(OsSync, MailboxPendTimesOut) {
    Bench b;
    Mailbox& mbx = b.os.create_mailbox("m", 4, 1);
    bool ok = true;
    uint32_t ltime = 0;
    b.os.create_task("t", 5, [&](TaskContext& c) {
        uint32_t msg = 0;
        ok = c.mbx_pend(mbx, &msg, 3);
        ltime = c.clk_getltime();
    });
    sc_core::sc_start(b.cycle(5 * Bench::kTickCycles));
    EXPECT_FALSE(ok);
    EXPECT_EQ(ltime, 3u);
}

}  // namespace
}  // namespace dm642
