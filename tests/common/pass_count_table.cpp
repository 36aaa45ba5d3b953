#include "tests/common/pass_count_table.hpp"

#include "compiler/compile.hpp"
#include "support/diagnostic.hpp"

#include <set>
#include <string>
#include <string_view>

namespace passplan::test_support {

// Why each row is minimal, briefly (two units, GL_COMBINE, ADD-only blending on gles11):
//  AB + CD      each product needs both units; no stage adds a second product: 2 passes.
//  ABCD         four textures, two units: AB, then ×CD with (DST_COLOR, ZERO).
//  1 − AC       one pass only through INTERPOLATE(1 − A, 1, C) on unit 1.
//  (A+B)(C+D)   A + B, then ×(C + D) computed by both units of the second pass.
//  A − BC       BC takes both units, and ADD-only blending cannot subtract the framebuffer:
//               spill BC, then A − T in one pass (3 passes without the copy lose on passes).
//  (AB+CD)(EF+GH)  two 2-pass sums, one kept in a temporary, then one multiplying pass.
//  t·C + t·D, t = A + B  four textures: 2 at least; factored, (A + B)·(C + D) is A + B,
//               then ×(C + D) by (DST_COLOR, ZERO). t is clamped in either form (a copy
//               stores it), so the factored form loses nothing.
//  t·C + E + t·D  five textures: 3 at least; (A + B)·(C + D) + E, its terms factored
//               across the sum, is A + B, ×(C + D), then +E.
//  A − AB       A·(1 − B), a factor alone being a product by 1: MODULATE(A, 1-B), one pass.
//  (A+B)C − AC  ((A + B) − A)·C = B·C: one pass.
//  1 − (1 − A)(1 − B)  the screen blend: A + (1 − A)·B = lerp(B, 1, A), one INTERPOLATE.
//  1 − (B + (1 − A))  the complement through the sum, (1 − (1 − A)) − B = A − B: SUBTRACT, one pass.
//  AC − BC      three textures; factored, (A − B)·C: SUBTRACT on units 0 and 1, then ×C.
//  the product-sum chain t2 = t1·C + t1·D, t1 = t0·C + t0·D, t0 = A + B: (A + B)(C + D)²
//               in 3 passes, one per factor. Two cannot: the last pass would have to
//               multiply in (C + D)², which needs C and D twice.
//  lerp(A, B, C.a)  three textures: 2 passes at least. (1 − C.a)·A by MODULATE with
//               1-TEXTURE.a on unit 1, then C.a·B added by (ONE, ONE), in RGB and alpha alike.
//  (A + B)·½    the halving as weights, ½A + ½B = lerp(A, B, ½): one INTERPOLATE with a
//               constant weight, where A + B then ×½ takes three stages.
//  A − B + ½    the signed offset, A + (1 − B) − ½: ADD_SIGNED(A, 1-B), one pass that clamps
//               once at the end (A − B first would clamp at 0 and lose up to 128 LSB).
//  (A − B)·½ + ½  the signed difference encoded in [0, 1]: ½A + ½(1 − B) = lerp(1 − B, A, ½),
//               one INTERPOLATE (as written, A − B clamps and a copy is needed for the rest).
//  2A·2B        the scales hoisted, 4·(A·B): MODULATE with scale 4 on unit 1, one pass.
const std::vector<PassCountRow> pass_count_rows = {
    {"gles11", "A", 1, 0},
    {"gles11", "AB", 1, 0},
    {"gles11", "AB + CD", 2, 0},
    {"gles11", "ABC", 2, 0},
    {"gles11", "ABCD", 2, 0},
    {"gles11", "A - B", 1, 0},
    {"gles11", "A + B + C", 2, 0},
    {"gles11", "dot3(A, B)", 1, 0},
    {"gles11", "lerp(A, B, color)", 1, 0},
    // The colour needs no unit: re-associated, (A·B)·color is A·(B·color) in two units.
    {"gles11", "AB color", 1, 0},
    {"gles11", "2 AB color", 1, 0},
    {"gles11", "1 - AC", 1, 0},
    {"gles11", "2AB", 1, 0},
    {"gles11", "4A", 1, 0},
    {"gles11", "0.5A", 1, 0},
    {"gles11", "A * color", 1, 0},
    {"gles11", "(A + B)(C + D)", 2, 0},
    {"gles11", "A - BC", 2, 1},
    {"gles11", "(AB + CD)(EF + GH)", 5, 1},
    {"gles11", "AB + CD + EF", 3, 0},
    {"gles11", "lerp(A, B, C.a)", 2, 0},
    {"gles11", "let t = A + B; out = t*C + t*D;", 2, 0},
    {"gles11", "A*C - B*C", 2, 0},
    {"gles11", "A - A*B", 1, 0},
    {"gles11", "(A + B)*C - A*C", 1, 0},
    {"gles11", "1 - (B + (1 - A))", 1, 0},
    {"gles11", "1 - (1 - A)*(1 - B)", 1, 0},
    {"gles11", "let t = A + B; out = t*C + E + t*D;", 3, 0},
    {"gles11", "let t0 = A + B; let t1 = t0*C + t0*D; let t2 = t1*C + t1*D; out = t2;", 3, 0},
    {"gles11", "A.a*B + (1 - A.a)*C", 2, 0},
    {"gles11", "(A + B) * 0.5", 1, 0},
    {"gles11", "A - B + 0.5", 1, 0},
    {"gles11", "(A - B)*0.5 + 0.5", 1, 0},
    {"gles11", "(2*A)*(2*B)", 1, 0},
    {"gles11-ext", "ABCD", 1, 0},
    {"gles11-ext", "AB + CD", 2, 0},
    {"gles11-ext", "A - BC", 1, 0},
    {"gles11-ext", "(A + B)(C + D)", 2, 0},
    {"gl13", "ABCD", 1, 0},
    {"gl13", "dot3(A, B)", 1, 0},
    {"gl13", "AB + CD", 2, 0},
    {"gl13", "lerp(A, B, C.a)", 2, 0},
    {"gl14", "min(A, B)", 2, 0},
    {"gl14", "max(AB, C)", 1 + 1, 0},
    {"gl11", "A", 1, 0},
    {"gl11", "AB", 2, 0},
    {"gl11", "A * color", 1, 0},
    {"gl11", "A + B", 2, 0},
    {"gl11", "0.5A", 1, 0},
    // Bound RGB, A keeps the primary alpha of 1: the first pass also writes the output's alpha.
    {"gl11", "out.rgb = AB;", 2, 0},
    {"gl11", "out.rgb = A + B;", 2, 0},
    // m3g: two classic units and five blend presets. ABC multiplies by MODULATE (ZERO,
    // SRC_COLOR); 2AB doubles by MODULATE_X2 (DST_COLOR, SRC_COLOR), as the units cannot scale.
    {"m3g", "A", 1, 0},
    {"m3g", "AB", 1, 0},
    {"m3g", "A * color", 1, 0},
    {"m3g", "0.5A", 1, 0},
    {"m3g", "ABC", 2, 0},
    {"m3g", "ABCD", 2, 0},
    {"m3g", "2AB", 2, 0},
    // Inputs whose alpha is never read are bound RGB: each unit keeps the primary alpha of
    // 1, so ALPHA_ADD (SRC_ALPHA, ONE) adds, and the first pass writes the output's alpha.
    {"m3g", "out.rgb = A + B;", 1, 0},
    {"m3g", "out.rgb = AB + CD;", 2, 0},
    {"m3g", "out.rgb = ABC + D;", 3, 0},
};

std::vector<PassCountRow> es_pass_count_rows() {
    std::vector<PassCountRow> rows;
    std::set<std::string> expressions;
    for (const PassCountRow& row : pass_count_rows) {
        if (!expressions.insert(row.expression).second) continue;
        for (const char* target : {"gles11", "gles11-ext", "mesa-gles11", "m3g"}) {
            const PassCountRow* own = nullptr;
            for (const PassCountRow& other : pass_count_rows)
                if (std::string_view(other.target) == target && std::string_view(other.expression) == row.expression) own = &other;
            try {
                compiler::compile(row.expression, "<expr>", compiler::builtin_target(target));
            } catch (const InputError&) {
                continue; // the target cannot compute it (min on gles11)
            }
            rows.push_back(own ? *own : PassCountRow{target, row.expression, -1, -1});
        }
    }
    return rows;
}

} // namespace passplan::test_support
