#pragma once
// A span: up to span_capacity (256) horizontally adjacent pixels of one row, the unit of
// work of the executor, and the stage list that runs over it (the SkRasterPipeline pattern).
//
// Every stage is a plain function that loops over the span's lanes; a compiled pass is a
// vector of {function, context} built once, so nothing per pixel is virtual or allocated.
// Colour values travel in 16-bit lanes, one array per channel (8-bit values, with headroom
// for the products the units form before they round).

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace passplan::runtime {

inline constexpr int span_capacity = 256;
inline constexpr int max_texture_units = 8;

// The lanes a stage may read or write for a span of `count`: whole blocks of 64, a multiple
// of every SIMD width (lane_kernels.hpp), so that materialised operands cover what a
// kernel rounds the count up to.
constexpr int lanes_in_use(int count) { return (count + 63) / 64 * 64; }
static_assert(span_capacity % 64 == 0);

// Four channels (r, g, b, a) of span_capacity lanes.
struct Lanes {
    alignas(64) std::uint16_t channel[4][span_capacity];
};

// One RGBA value in every lane, shared: a constant operand or blend factor that a pass reads
// (built only for the passes that read one, a span's worth of lanes per channel).
inline std::shared_ptr<const Lanes> constant_lanes(std::uint16_t r, std::uint16_t g, std::uint16_t b, std::uint16_t a) {
    auto lanes = std::make_shared<Lanes>();
    const std::uint16_t value[4] = {r, g, b, a};
    for (int channel = 0; channel < 4; ++channel)
        for (int i = 0; i < span_capacity; ++i) lanes->channel[channel][i] = value[channel];
    return lanes;
}

struct SpanState {
    int x = 0;                // column of lane 0
    int row = 0;              // image row, counted from the top
    int window_y = 0;         // the same row in window coordinates (from the bottom)
    int count = 0;            // lanes in use
    std::size_t first_pixel = 0; // row·width + x: index of lane 0 in the framebuffer

    std::array<Lanes, max_texture_units> texel; // what each unit samples (all units sample first)
    Lanes primary;      // Cf
    Lanes previous;     // Cp between units; the fragment colour after the last unit
    Lanes next;         // a unit's result before it becomes `previous`
    Lanes scratch[3];   // materialised combiner operands (1 − x, alpha broadcast)
    Lanes destination;  // framebuffer contents under the span (values or codes, see fragment_ops)
    Lanes output;       // codes to store
    alignas(64) float previous_float[4][span_capacity]; // Cp of the float-chain models (float_chain.hpp)
    alignas(64) float previous_complemented[4][span_capacity]; // x where previous_float is 1 − x
    bool previous_is_complement[4] = {};
    alignas(64) float destination_float[4][span_capacity]; // float32 framebuffers
    alignas(64) float output_float[4][span_capacity];
    alignas(64) std::uint16_t dither_threshold[span_capacity];
    alignas(64) std::uint32_t fragment_depth[span_capacity]; // geometry: per-lane depth codes
    alignas(64) double fog_coordinate[span_capacity];        // c of passes with fog (runtime/fog.hpp)
    alignas(64) std::uint8_t alive[span_capacity]; // 0 once a test discards the fragment
};

// The calling thread's span while the lease lives: made once per thread and kept, since a
// span is about 50 KB and making and zeroing one for every execution cost a light pass at
// 1024² several per cent of its time. A thread works on one tile at a time and every stage
// writes the lanes it reads, so one span a thread serves the executor and the scene renderer;
// a lease taken while the thread's span is leased (an execution nested in another on the same
// thread) gets a span of its own.
class SpanLease {
public:
    SpanLease() {
        Kept& kept = thread_kept();
        if (!kept.leased) {
            kept.leased = true;
            span_ = kept.span.get();
        } else {
            own_ = std::make_unique<SpanState>();
            span_ = own_.get();
        }
    }
    ~SpanLease() {
        if (!own_) thread_kept().leased = false;
    }
    SpanLease(const SpanLease&) = delete;
    SpanLease& operator=(const SpanLease&) = delete;

    SpanState& span() const { return *span_; }

private:
    struct Kept {
        std::unique_ptr<SpanState> span = std::make_unique<SpanState>();
        bool leased = false;
    };
    static Kept& thread_kept() {
        thread_local Kept kept;
        return kept;
    }
    std::unique_ptr<SpanState> own_;
    SpanState* span_ = nullptr;
};

using StageFunction = void (*)(SpanState& span, const void* context);

struct Stage {
    StageFunction function;
    const void* context;
};

inline void run_stages(const std::vector<Stage>& stages, SpanState& span) {
    for (const Stage& stage : stages) stage.function(span, stage.context);
}

} // namespace passplan::runtime
