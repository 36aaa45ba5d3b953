#include "compiler/lower.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace passplan::compiler {

namespace {

using ir::NodeId;
using ir::Op;

// Line and column of byte offsets, by binary search over line starts: `locate` scans from
// the start each time, which is quadratic over a large program.
class LineIndex {
public:
    explicit LineIndex(std::string_view text) {
        line_starts_.push_back(0);
        for (std::size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') line_starts_.push_back(i + 1);
        size_ = text.size();
    }

    SourceLocation locate(ast::Span span) const {
        std::size_t offset = std::min(span.offset, size_);
        auto after = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
        SourceLocation location;
        location.line = int(after - line_starts_.begin());
        location.column = int(offset - *(after - 1)) + 1;
        location.offset = offset;
        location.length = std::max<std::size_t>(span.length, 1);
        return location;
    }

private:
    std::vector<std::size_t> line_starts_;
    std::size_t size_ = 0;
};

class Lowering {
public:
    Lowering(ir::Graph& graph) : graph_(graph), lines_(graph.source_text) {}

    void define(const ast::Let& let) { bindings_[let.name.text] = lower(let.value); }

    NodeId lower(const ast::Expression& expression) {
        return std::visit([&](const auto& node) { return lower_node(node); }, expression);
    }

private:
    ir::Graph& graph_;
    LineIndex lines_;
    std::unordered_map<std::string, NodeId> bindings_;

    SourceLocation at(ast::Span span) const { return lines_.locate(span); }

    NodeId lower_node(const ast::Number& number) { return graph_.constant(number.value, at(number.span)); }

    NodeId lower_node(const ast::Color& color) { return graph_.constant(color.rgba, at(color.span)); }

    NodeId lower_node(const ast::VertexColor& color) { return graph_.primary_color(at(color.span)); }

    NodeId lower_node(const ast::Name& name) {
        if (name.kind == ast::NameKind::texture) return graph_.texture(name.text, at(name.span));
        auto found = bindings_.find(name.text);
        // The grammar rejects a use before its `let`, so this is a bug, not bad input.
        if (found == bindings_.end()) throw std::logic_error("lower: '" + name.text + "' used before its let");
        return found->second;
    }

    NodeId lower_node(const ast::Box<ast::Negate>& negate) {
        NodeId operand = lower(negate->operand);
        return graph_.binary(Op::Subtract, graph_.constant(0.0), operand, at(negate->span));
    }

    NodeId lower_node(const ast::Box<ast::Binary>& binary) {
        NodeId left = lower(binary->left);
        NodeId right = lower(binary->right);
        Op op = binary->op == ast::BinaryOperator::add        ? Op::Add
                : binary->op == ast::BinaryOperator::subtract ? Op::Subtract
                                                              : Op::Multiply;
        return graph_.binary(op, left, right, at(binary->span));
    }

    NodeId lower_node(const ast::Box<ast::Call>& call) {
        std::vector<NodeId> arguments;
        for (const auto& argument : call->arguments) arguments.push_back(lower(argument));
        if (int(arguments.size()) != ast::argument_count(call->function))
            throw std::logic_error("lower: wrong argument count reached the compiler");
        switch (call->function) {
        case ast::Function::lerp: return graph_.lerp(arguments[0], arguments[1], arguments[2], at(call->span));
        case ast::Function::dot3: return graph_.binary(Op::Dot3, arguments[0], arguments[1], at(call->span));
        case ast::Function::min: return graph_.binary(Op::Min, arguments[0], arguments[1], at(call->span));
        case ast::Function::max: return graph_.binary(Op::Max, arguments[0], arguments[1], at(call->span));
        }
        throw std::logic_error("lower: unknown function");
    }

    NodeId lower_node(const ast::Box<ast::Swizzle>& swizzle) {
        NodeId operand = lower(swizzle->operand);
        std::array<int, 4> channels = swizzle->channels();
        std::array<std::uint8_t, 4> pattern{};
        for (std::size_t i = 0; i < 4; ++i) pattern[i] = std::uint8_t(channels[i]);
        return graph_.swizzle(operand, pattern, at(swizzle->span));
    }
};

} // namespace

ir::Graph lower(const ast::Program& program, std::string_view source_name, std::string_view source_text) {
    ir::Graph graph;
    graph.source_name = std::string(source_name);
    graph.source_text = std::string(source_text);
    Lowering lowering(graph);

    // Statements in order: every name a `let` uses is bound before it, so no lowering
    // recurses through a chain of bindings.
    std::optional<NodeId> rgb, alpha;
    for (const ast::Statement& statement : program.statements) {
        if (const auto* let = std::get_if<ast::Let>(&statement)) {
            lowering.define(*let);
        } else if (const auto* output = std::get_if<ast::Output>(&statement)) {
            NodeId value = lowering.lower(output->value);
            if (output->channels != ast::OutputChannels::alpha) rgb = value;
            if (output->channels != ast::OutputChannels::rgb) alpha = value;
        }
    }
    if (!rgb) rgb = graph.constant(ir::Vec4{0, 0, 0, 1});
    if (!alpha) alpha = graph.constant(1.0);
    graph.output = {*rgb, *alpha};
    return graph;
}

} // namespace passplan::compiler
