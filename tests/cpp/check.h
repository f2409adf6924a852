// The core's C++ tests register themselves here: TEST(name) { ... } defines a
// case, CHECK(condition, format, ...) records a failure (file, line, message) and
// lets the case go on, so one run reports every broken invariant. check_main.cpp
// runs the cases in name order, or those whose names contain an argument.
#pragma once

#include <cstdio>
#include <vector>

namespace check {

struct Case {
    const char *name;
    void (*body)();
};

inline std::vector<Case> &cases() {
    static std::vector<Case> all;
    return all;
}

// Failed checks of the case now running.
inline int &failures() {
    static int count = 0;
    return count;
}

struct Registered {
    Registered(const char *name, void (*body)()) { cases().push_back({name, body}); }
};

}  // namespace check

#define TEST(name)                                                          \
    static void test_##name();                                              \
    static const ::check::Registered registered_##name{#name, test_##name}; \
    static void test_##name()

#define CHECK(condition, ...)                                             \
    do {                                                                  \
        if (!(condition)) {                                               \
            ++::check::failures();                                        \
            std::printf("  %s:%d: %s: ", __FILE__, __LINE__, #condition); \
            std::printf(__VA_ARGS__);                                     \
            std::printf("\n");                                            \
        }                                                                 \
    } while (0)
