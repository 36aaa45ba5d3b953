#include "compiler/blend_forms.hpp"

namespace passplan::compiler {

const char* name_of(BlendForm form) {
    switch (form) {
    case BlendForm::Replace: return "replace";
    case BlendForm::Add: return "add";
    case BlendForm::Multiply: return "multiply";
    case BlendForm::ComplementOfDestination: return "source times one minus destination";
    case BlendForm::ComplementOfSource: return "destination times one minus source";
    case BlendForm::TwiceProduct: return "twice the product";
    case BlendForm::SourceMinusDestination: return "source minus destination";
    case BlendForm::DestinationMinusSource: return "destination minus source";
    case BlendForm::Minimum: return "minimum";
    case BlendForm::Maximum: return "maximum";
    case BlendForm::LerpBySourceAlpha: return "lerp by source alpha";
    case BlendForm::AddTimesSourceAlpha: return "add times source alpha";
    }
    return "?";
}

bool uses_source_alpha(BlendForm form) {
    return form == BlendForm::LerpBySourceAlpha || form == BlendForm::AddTimesSourceAlpha;
}

std::vector<BlendRealization> realizations(BlendForm form, ChannelGroup group, const Target& target) {
    using F = BlendFactor;
    using E = BlendEquation;
    const bool alpha = group == ChannelGroup::Alpha;
    std::vector<BlendRealization> candidates;
    auto add = [&](F source, F destination, E equation = E::Add) {
        candidates.push_back(BlendRealization{source, destination, equation, true});
    };
    switch (form) {
    case BlendForm::Replace: candidates.push_back(BlendRealization{F::One, F::Zero, E::Add, false}); break;
    case BlendForm::Add: add(F::One, F::One); break;
    case BlendForm::Multiply:
        add(F::DstColor, F::Zero);
        add(F::Zero, F::SrcColor);
        if (alpha) { add(F::DstAlpha, F::Zero); add(F::Zero, F::SrcAlpha); }
        break;
    case BlendForm::ComplementOfDestination:
        add(F::OneMinusDstColor, F::Zero);
        if (alpha) add(F::OneMinusDstAlpha, F::Zero);
        break;
    case BlendForm::ComplementOfSource:
        add(F::Zero, F::OneMinusSrcColor);
        if (alpha) add(F::Zero, F::OneMinusSrcAlpha);
        break;
    case BlendForm::TwiceProduct:
        add(F::DstColor, F::SrcColor);
        if (alpha) { add(F::DstAlpha, F::SrcAlpha); add(F::DstColor, F::SrcAlpha); add(F::DstAlpha, F::SrcColor); }
        break;
    case BlendForm::SourceMinusDestination: add(F::One, F::One, E::Subtract); break;
    case BlendForm::DestinationMinusSource: add(F::One, F::One, E::ReverseSubtract); break;
    case BlendForm::Minimum: add(F::One, F::One, E::Min); break;
    case BlendForm::Maximum: add(F::One, F::One, E::Max); break;
    case BlendForm::LerpBySourceAlpha:
        if (!alpha) add(F::SrcAlpha, F::OneMinusSrcAlpha);
        break;
    case BlendForm::AddTimesSourceAlpha:
        if (!alpha) add(F::SrcAlpha, F::One);
        break;
    }
    std::vector<BlendRealization> allowed;
    for (const auto& candidate : candidates) {
        if (!candidate.enabled) {
            allowed.push_back(candidate);
            continue;
        }
        if (target.allows_blend(candidate.source, candidate.destination, candidate.equation))
            allowed.push_back(candidate);
    }
    return allowed;
}

} // namespace passplan::compiler
