// Field-by-field equality of two records for tests that compare two ways of doing the same
// work; the failure names the first field that differs.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>

namespace dm642::testing {

struct FieldPair {
    const char* name;
    uint64_t got;
    uint64_t want;
};

inline ::testing::AssertionResult same_fields(std::initializer_list<FieldPair> fields) {
    for (const FieldPair& f : fields) {
        if (f.got != f.want)
            return ::testing::AssertionFailure() << f.name << " " << f.got << " != " << f.want;
    }
    return ::testing::AssertionSuccess();
}

}  // namespace dm642::testing
