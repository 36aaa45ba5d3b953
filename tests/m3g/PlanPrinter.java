import java.lang.reflect.Field;
import java.lang.reflect.Method;
import java.util.IdentityHashMap;
import java.util.Map;

import javax.microedition.m3g.Appearance;
import javax.microedition.m3g.Background;
import javax.microedition.m3g.CompositingMode;
import javax.microedition.m3g.Fog;
import javax.microedition.m3g.Image2D;
import javax.microedition.m3g.Texture2D;

/**
 * Calls the steps() of each emitted plan class and prints the M3G state each step holds, read
 * back through M3G's getters, one line per object; floats as their IEEE bits.
 * Arguments: CLASS:INPUT,INPUT,... for each class (the inputs in steps()' order).
 */
public final class PlanPrinter {
    private PlanPrinter() {}

    private static String bits(float value) { return String.format("%08x", Float.floatToIntBits(value)); }

    private static String function(int function) {
        switch (function) {
        case Texture2D.FUNC_ADD: return "ADD";
        case Texture2D.FUNC_BLEND: return "BLEND";
        case Texture2D.FUNC_DECAL: return "DECAL";
        case Texture2D.FUNC_MODULATE: return "MODULATE";
        case Texture2D.FUNC_REPLACE: return "REPLACE";
        default: return "?" + function;
        }
    }

    private static String blending(int mode) {
        switch (mode) {
        case CompositingMode.ALPHA: return "ALPHA";
        case CompositingMode.ALPHA_ADD: return "ALPHA_ADD";
        case CompositingMode.MODULATE: return "MODULATE";
        case CompositingMode.MODULATE_X2: return "MODULATE_X2";
        case CompositingMode.REPLACE: return "REPLACE";
        default: return "?" + mode;
        }
    }

    public static void main(String[] arguments) throws Exception {
        StringBuilder out = new StringBuilder();
        for (String argument : arguments) {
            int colon = argument.indexOf(':');
            String className = argument.substring(0, colon);
            String[] inputs = argument.substring(colon + 1).isEmpty() ? new String[0] : argument.substring(colon + 1).split(",");
            Class<?> plan = Class.forName(className);
            Map<Image2D, String> names = new IdentityHashMap<>();
            Object[] images = new Object[inputs.length];
            Class<?>[] types = new Class<?>[inputs.length];
            for (int i = 0; i < inputs.length; ++i) {
                Image2D image = new Image2D(Image2D.RGBA, 1, 1);
                names.put(image, inputs[i]);
                images[i] = image;
                types[i] = Image2D.class;
            }
            Method steps = plan.getMethod("steps", types);
            Object[] result = (Object[]) steps.invoke(null, images);
            Field dither = plan.getField("DITHER");
            out.append(className).append(" dither=").append(dither.getBoolean(null)).append('\n');
            for (Object step : result) {
                Class<?> type = step.getClass();
                Appearance appearance = (Appearance) type.getField("appearance").get(step);
                Background clear = (Background) type.getField("clear").get(step);
                if (clear != null) {
                    out.append("clear color=").append(String.format("%08x", clear.getColor()))
                       .append(" colorClear=").append(clear.isColorClearEnabled())
                       .append(" depthClear=").append(clear.isDepthClearEnabled()).append('\n');
                    continue;
                }
                out.append("pass vertexColor=").append(type.getField("vertexColor").getBoolean(step))
                   .append(" defaultColor=").append(String.format("%08x", type.getField("defaultColor").getInt(step)))
                   .append(" windowDepth=").append(bits(type.getField("windowDepth").getFloat(step))).append('\n');
                for (int unit = 0; unit < 8; ++unit) {
                    Texture2D texture = appearance.getTexture(unit);
                    if (texture == null) continue;
                    out.append("  unit ").append(unit).append(' ').append(names.get(texture.getImage()))
                       .append(' ').append(function(texture.getBlending()))
                       .append(" color=").append(String.format("%06x", texture.getBlendColor()))
                       .append(" filter=").append(texture.getLevelFilter() == Texture2D.FILTER_BASE_LEVEL &&
                                                  texture.getImageFilter() == Texture2D.FILTER_NEAREST ? "base,nearest" : "other")
                       .append(" wrap=").append(texture.getWrappingS() == Texture2D.WRAP_CLAMP &&
                                                texture.getWrappingT() == Texture2D.WRAP_CLAMP ? "clamp" : "other").append('\n');
                }
                CompositingMode mode = appearance.getCompositingMode();
                out.append("  blending=").append(blending(mode.getBlending()))
                   .append(" threshold=").append(bits(mode.getAlphaThreshold()))
                   .append(" depthTest=").append(mode.isDepthTestEnabled())
                   .append(" depthWrite=").append(mode.isDepthWriteEnabled())
                   .append(" colorWrite=").append(mode.isColorWriteEnabled())
                   .append(" alphaWrite=").append(mode.isAlphaWriteEnabled())
                   .append(" offset=").append(bits(mode.getDepthOffsetFactor())).append(',')
                   .append(bits(mode.getDepthOffsetUnits())).append('\n');
                Fog fog = appearance.getFog();
                if (fog != null)
                    out.append("  fog ").append(fog.getMode() == Fog.LINEAR ? "LINEAR" : "EXPONENTIAL")
                       .append(" near=").append(bits(fog.getNearDistance()))
                       .append(" far=").append(bits(fog.getFarDistance()))
                       .append(" density=").append(bits(fog.getDensity()))
                       .append(" color=").append(String.format("%06x", fog.getColor())).append('\n');
            }
        }
        System.out.print(out);
    }
}
