#pragma once
// Programs whose values are shared line after line, for the planner's tests and its compile
// benchmark: as trees they double with every line, so a planner that expands them is seen.

#include <string>

namespace passplan::test_support {

// `let a0 = FIRST; let a1 = a0 * a0; …; out = aN;`
inline std::string squaring_chain(const std::string& first, int squarings) {
    std::string program = "let a0 = " + first + ";";
    for (int i = 1; i <= squarings; ++i)
        program += " let a" + std::to_string(i) + " = a" + std::to_string(i - 1) + " * a" + std::to_string(i - 1) + ";";
    return program + " out = a" + std::to_string(squarings) + ";";
}

// `let t0 = A + B; let tK = t(K−1) * C + t(K−1) * D; …; out = tN;`
inline std::string product_sum_chain(int depth) {
    std::string program = "let t0 = A + B;";
    for (int k = 1; k <= depth; ++k) {
        const std::string previous = "t" + std::to_string(k - 1);
        program += " let t" + std::to_string(k) + " = " + previous + " * C + " + previous + " * D;";
    }
    return program + " out = t" + std::to_string(depth) + ";";
}

} // namespace passplan::test_support
