// Clock domains with integer cycle counts. Every model keeps time as 64-bit cycle counts and
// derives sc_time from the absolute count, so no rounding error accumulates: 1/600 MHz is
// 1666.67 ps, and adding a rounded period 10^6 times would drift by 0.33 us.
#pragma once

#include <systemc>

#include <cstdint>
#include <string>
#include <type_traits>

namespace dm642 {

class ClockDomain {
public:
    // frequency_hz must be positive; the constructor throws std::invalid_argument otherwise.
    ClockDomain(std::string name, uint64_t frequency_hz);

    const std::string& name() const { return name_; }
    uint64_t frequency_hz() const { return frequency_hz_; }

    // Time (from t = 0) at which cycle number `cycles` begins: ceil(cycles * 1e12 / f) ps.
    sc_core::sc_time time_of_cycle(uint64_t cycles) const;  // inline below
    // Index of the cycle that is running at time t (floor).
    uint64_t cycle_at(const sc_core::sc_time& t) const {
        const uint64_t ps = t.value();  // the platform runs at 1 ps resolution
        return ps <= max_fast_ps_ ? ps * den_ / num_ : cycle_at_wide(ps);
    }
    // First cycle boundary at or after t.
    uint64_t next_cycle_at_or_after(const sc_core::sc_time& t) const {
        const uint64_t ps = t.value();
        if (ps > max_fast_ps_) {
            const uint64_t c = cycle_at_wide(ps);
            return ps_of_cycle(c) < ps ? c + 1 : c;
        }
        // With ps * den = c * num + r, cycle c's edge ceil(c * num / den) lies before ps
        // exactly when r >= den: one division (quotient and remainder) instead of two.
        const uint64_t scaled = ps * den_;
        const uint64_t c = scaled / num_;
        return scaled - c * num_ >= den_ ? c + 1 : c;
    }
    // Delay from `now` until `cycles` full cycles after the next cycle boundary at or after now.
    // Models use this to wait for "N cycles from here" without drift.
    sc_core::sc_time delay_for(const sc_core::sc_time& now, uint64_t cycles) const {
        return time_of_cycle(next_cycle_at_or_after(now) + cycles) - now;
    }
    // Duration of `cycles` cycles measured from t = 0 (same as time_of_cycle).
    sc_core::sc_time duration(uint64_t cycles) const { return time_of_cycle(cycles); }

private:
    std::string name_;
    uint64_t frequency_hz_;
    // Picoseconds of time_of_cycle(cycles), without building an sc_time; rounded up, the
    // first picosecond at or after the true edge, so cycle_at() inverts it. Inline: the
    // models convert several times per transaction.
    uint64_t ps_of_cycle(uint64_t cycles) const {
        return cycles <= max_fast_cycles_ ? (cycles * num_ + den_ - 1) / den_
                                          : ps_of_cycle_wide(cycles);
    }
    // The same in 128-bit arithmetic, beyond the 64-bit range of the fast forms.
    uint64_t ps_of_cycle_wide(uint64_t cycles) const;
    uint64_t cycle_at_wide(uint64_t ps) const;

    // 1e12 / f as the reduced fraction num_ / den_: every model converts cycles and times
    // several times per transaction, and with the fraction reduced the products fit 64 bits
    // for any realistic run (the 128-bit path remains for the rest), which avoids a 128-bit
    // division per conversion. Results are identical either way.

    uint64_t num_ = 0;
    uint64_t den_ = 1;
    uint64_t max_fast_cycles_ = 0;  // time_of_cycle() is exact in 64 bits up to here
    uint64_t max_fast_ps_ = 0;      // cycle_at() likewise
};

// Picoseconds in an sc_time; the platform runs at the default 1 ps resolution (checked at
// elaboration by check_time_resolution()).
uint64_t to_ps(const sc_core::sc_time& t);

// The sc_time of `ps` picoseconds, the value sc_time::from_value(ps) gives, without the call
// into libsystemc: from_value is out of line, and the models convert cycles to sc_time about
// 1.3 M times in 25 default frames (2.6% of the run's instructions were the call and
// time_of_cycle's own). sc_time is a standard-layout class whose only member is its value, so the
// object and that member are pointer-interconvertible ([basic.compound]) and the value is written
// through a pointer to it.
inline sc_core::sc_time from_ps(uint64_t ps) {
    using Value = sc_core::sc_time::value_type;
    static_assert(
        std::is_standard_layout_v<sc_core::sc_time> && sizeof(sc_core::sc_time) == sizeof(Value),
        "sc_time is no longer one value_type: use sc_time::from_value");
    sc_core::sc_time t;
    *reinterpret_cast<Value*>(&t) = ps;
    return t;
}

inline sc_core::sc_time ClockDomain::time_of_cycle(uint64_t cycles) const {
    return from_ps(ps_of_cycle(cycles));
}

// Throws std::logic_error unless the kernel's time resolution is 1 ps.
void check_time_resolution();

uint64_t mhz_to_hz(double mhz);

}  // namespace dm642
