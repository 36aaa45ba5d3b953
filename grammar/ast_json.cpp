#include "grammar/ast_json.hpp"

#include <nlohmann/json.hpp>

namespace passplan::grammar {

namespace {

using nlohmann::json;

json with_span(json node, ast::Span span) {
    node["offset"] = span.offset;
    node["length"] = span.length;
    return node;
}

std::string_view notation_name(ast::ColorNotation notation) {
    switch (notation) {
    case ast::ColorNotation::rgb: return "rgb";
    case ast::ColorNotation::rgba: return "rgba";
    case ast::ColorNotation::hex6: return "hex6";
    case ast::ColorNotation::hex8: return "hex8";
    }
    return "rgb";
}

std::string_view channels_name(ast::OutputChannels channels) {
    switch (channels) {
    case ast::OutputChannels::rgba: return "rgba";
    case ast::OutputChannels::rgb: return "rgb";
    case ast::OutputChannels::alpha: return "a";
    }
    return "rgba";
}

json name_json(const ast::Name& name) {
    return with_span({{"kind", "name"},
                      {"name", name.text},
                      {"refers_to", name.kind == ast::NameKind::texture ? "texture" : "let"}},
                     name.span);
}

json expression_json(const ast::Expression& expression);

struct ExpressionJson {
    json operator()(const ast::Number& number) const {
        return with_span({{"kind", "number"}, {"value", number.value}}, number.span);
    }
    json operator()(const ast::Color& color) const {
        return with_span(
            {{"kind", "color"}, {"notation", notation_name(color.notation)}, {"rgba", color.rgba}},
            color.span);
    }
    json operator()(const ast::VertexColor& vertex) const {
        return with_span({{"kind", "vertex_color"}}, vertex.span);
    }
    json operator()(const ast::Name& name) const { return name_json(name); }
    json operator()(const ast::Box<ast::Negate>& negate) const {
        return with_span({{"kind", "negate"}, {"operand", expression_json(negate->operand)}},
                         negate->span);
    }
    json operator()(const ast::Box<ast::Binary>& binary) const {
        return with_span({{"kind", "binary"},
                          {"operator", ast::operator_symbol(binary->op)},
                          {"left", expression_json(binary->left)},
                          {"right", expression_json(binary->right)}},
                         binary->span);
    }
    json operator()(const ast::Box<ast::Call>& call) const {
        json arguments = json::array();
        for (const ast::Expression& argument : call->arguments) {
            arguments.push_back(expression_json(argument));
        }
        return with_span({{"kind", "call"},
                          {"function", ast::function_name(call->function)},
                          {"arguments", std::move(arguments)}},
                         call->span);
    }
    json operator()(const ast::Box<ast::Swizzle>& swizzle) const {
        static const char letters[] = "rgba";
        json channels = json::array();
        for (int channel : swizzle->channels())
            channels.push_back(std::string(1, letters[channel]));
        return with_span({{"kind", "swizzle"},
                          {"pattern", swizzle->pattern},
                          {"channels", std::move(channels)},
                          {"operand", expression_json(swizzle->operand)}},
                         swizzle->span);
    }
};

json expression_json(const ast::Expression& expression) {
    return std::visit(ExpressionJson{}, expression);
}

json statement_json(const ast::Statement& statement) {
    if (auto* declaration = std::get_if<ast::TextureDeclaration>(&statement)) {
        json names = json::array();
        for (const ast::Name& name : declaration->names) names.push_back(name_json(name));
        return with_span({{"kind", "texture"}, {"names", std::move(names)}}, declaration->span);
    }
    if (auto* let = std::get_if<ast::Let>(&statement)) {
        return with_span(
            {{"kind", "let"}, {"name", let->name.text}, {"value", expression_json(let->value)}},
            let->span);
    }
    const ast::Output& output = std::get<ast::Output>(statement);
    return with_span({{"kind", "output"},
                      {"channels", channels_name(output.channels)},
                      {"bare", output.bare},
                      {"value", expression_json(output.value)}},
                     output.span);
}

} // namespace

std::string program_to_json(const ast::Program& program) {
    json statements = json::array();
    for (const ast::Statement& statement : program.statements) {
        statements.push_back(statement_json(statement));
    }
    json document = {
        {"format", "passplan-ast"}, {"version", 1}, {"statements", std::move(statements)}};
    return document.dump(2) + "\n";
}

} // namespace passplan::grammar
