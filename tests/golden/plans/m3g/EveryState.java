/* (hand-written: every M3G state) * / \\u002a/
 * passplan plan for target m3g, rgba8888 framebuffer: 5 passes, 10 texture stages.
 *
 * steps() returns the plan's steps in order. For a pass, render (immediate mode) one quad
 * covering the viewport at window depth step.windowDepth, with texture coordinates 0..1
 * across it on every texture unit, using step.appearance. When step.vertexColor is false
 * the quad has no colour array and its VertexBuffer's default colour is step.defaultColor;
 * when true its vertex colours are the `color` input. For a clear, call
 * Graphics3D.clear(step.clear). Inputs are Image2D images of power-of-two size, RGBA
 * unless listed here:
 *   (none)
 * Where a pass fogs, the quad's vertices lie at the fog coordinate c as their eye distance.
 */
import javax.microedition.m3g.Appearance;
import javax.microedition.m3g.Background;
import javax.microedition.m3g.CompositingMode;
import javax.microedition.m3g.Fog;
import javax.microedition.m3g.Image2D;
import javax.microedition.m3g.Texture2D;

public final class EveryState {
    /** Whether the plan dithers: bind the target with the Graphics3D.DITHER hint. */
    public static final boolean DITHER = true;

    /** A pass (appearance) or a clear (background). */
    public static final class Step {
        public final Appearance appearance;
        public final Background clear;
        public final boolean vertexColor;
        public final int defaultColor;
        public final float windowDepth;

        Step(Appearance appearance, Background clear, boolean vertexColor, int defaultColor, float windowDepth) {
            this.appearance = appearance;
            this.clear = clear;
            this.vertexColor = vertexColor;
            this.defaultColor = defaultColor;
            this.windowDepth = windowDepth;
        }
    }

    private EveryState() {}

    private static Texture2D texture(Image2D image, int function) {
        Texture2D texture = new Texture2D(image);
        texture.setBlending(function);
        texture.setFiltering(Texture2D.FILTER_BASE_LEVEL, Texture2D.FILTER_NEAREST);
        texture.setWrapping(Texture2D.WRAP_CLAMP, Texture2D.WRAP_CLAMP);
        return texture;
    }

    public static Step[] steps(Image2D A, Image2D B, Image2D steps_, Image2D t_2x) {
        Step[] steps = new Step[7];
        // clear
        {
            Background background = new Background();
            background.setColor(0x280A141E);
            steps[0] = new Step(null, background, false, 0xFFFFFFFF, 0.0f);
        }
        // pass 1 -> framebuffer: pass 0 ?? \\
        {
            Appearance appearance = new Appearance();
            appearance.setTexture(0, texture(A, Texture2D.FUNC_REPLACE));
            {
                Texture2D texture = texture(B, Texture2D.FUNC_BLEND);
                texture.setBlendColor(0x00C86432);
                appearance.setTexture(1, texture);
            }
            CompositingMode compositing = new CompositingMode();
            compositing.setBlending(CompositingMode.REPLACE);
            compositing.setDepthTestEnable(false);
            compositing.setDepthWriteEnable(false);
            appearance.setCompositingMode(compositing);
            steps[1] = new Step(appearance, null, false, 0x00FF8000, 0.0f);
        }
        // pass 2 -> framebuffer: pass 1 ?? \\
        {
            Appearance appearance = new Appearance();
            appearance.setTexture(0, texture(B, Texture2D.FUNC_MODULATE));
            appearance.setTexture(1, texture(steps_, Texture2D.FUNC_ADD));
            CompositingMode compositing = new CompositingMode();
            compositing.setBlending(CompositingMode.ALPHA);
            appearance.setCompositingMode(compositing);
            Fog fog = new Fog();
            fog.setMode(Fog.LINEAR);
            fog.setLinear(0.5f, 2.0f);
            fog.setColor(0x00090807);
            appearance.setFog(fog);
            steps[2] = new Step(appearance, null, true, 0xFFFFFFFF, 0.25f);
        }
        // pass 3 -> framebuffer: pass 2 ?? \\
        {
            Appearance appearance = new Appearance();
            appearance.setTexture(0, texture(steps_, Texture2D.FUNC_DECAL));
            appearance.setTexture(1, texture(t_2x, Texture2D.FUNC_REPLACE));
            CompositingMode compositing = new CompositingMode();
            compositing.setBlending(CompositingMode.ALPHA_ADD);
            compositing.setAlphaThreshold(102 / 255.0f);
            compositing.setDepthWriteEnable(false);
            compositing.setDepthOffset(-1.5f, 0.33333333f);
            appearance.setCompositingMode(compositing);
            steps[3] = new Step(appearance, null, false, 0x78FF8000, 0.5f);
        }
        // pass 4 -> framebuffer: pass 3 ?? \\
        {
            Appearance appearance = new Appearance();
            {
                Texture2D texture = texture(t_2x, Texture2D.FUNC_BLEND);
                texture.setBlendColor(0x00C86432);
                appearance.setTexture(0, texture);
            }
            appearance.setTexture(1, texture(A, Texture2D.FUNC_MODULATE));
            CompositingMode compositing = new CompositingMode();
            compositing.setBlending(CompositingMode.MODULATE);
            compositing.setAlphaThreshold(153 / 255.0f);
            compositing.setDepthTestEnable(false);
            compositing.setColorWriteEnable(false);
            appearance.setCompositingMode(compositing);
            Fog fog = new Fog();
            fog.setMode(Fog.EXPONENTIAL);
            fog.setDensity(0.75f);
            fog.setColor(0x00010203);
            appearance.setFog(fog);
            steps[4] = new Step(appearance, null, true, 0xFFFFFFFF, 0.75f);
        }
        // pass 5 -> framebuffer: pass 4 ?? \\
        {
            Appearance appearance = new Appearance();
            appearance.setTexture(0, texture(A, Texture2D.FUNC_ADD));
            appearance.setTexture(1, texture(B, Texture2D.FUNC_DECAL));
            CompositingMode compositing = new CompositingMode();
            compositing.setBlending(CompositingMode.MODULATE_X2);
            compositing.setAlphaWriteEnable(false);
            appearance.setCompositingMode(compositing);
            steps[5] = new Step(appearance, null, false, 0xF0FF8000, 1.0f);
        }
        // clear
        {
            Background background = new Background();
            background.setColorClearEnable(false);
            steps[6] = new Step(null, background, false, 0xFFFFFFFF, 0.0f);
        }
        return steps;
    }
}
