/* out = (((A * B) * C) * D);
 * passplan plan for target m3g, rgba8888 framebuffer: 2 passes, 4 texture stages.
 *
 * steps() returns the plan's steps in order. For a pass, render (immediate mode) one quad
 * covering the viewport at window depth step.windowDepth, with texture coordinates 0..1
 * across it on every texture unit, using step.appearance. When step.vertexColor is false
 * the quad has no colour array and its VertexBuffer's default colour is step.defaultColor;
 * when true its vertex colours are the `color` input. For a clear, call
 * Graphics3D.clear(step.clear). Inputs are Image2D images of power-of-two size, RGBA
 * unless listed here:
 *   (none)
 */
import javax.microedition.m3g.Appearance;
import javax.microedition.m3g.Background;
import javax.microedition.m3g.CompositingMode;
import javax.microedition.m3g.Image2D;
import javax.microedition.m3g.Texture2D;

public final class ProductOfFour {
    /** Whether the plan dithers: bind the target with the Graphics3D.DITHER hint. */
    public static final boolean DITHER = false;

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

    private ProductOfFour() {}

    private static Texture2D texture(Image2D image, int function) {
        Texture2D texture = new Texture2D(image);
        texture.setBlending(function);
        texture.setFiltering(Texture2D.FILTER_BASE_LEVEL, Texture2D.FILTER_NEAREST);
        texture.setWrapping(Texture2D.WRAP_CLAMP, Texture2D.WRAP_CLAMP);
        return texture;
    }

    public static Step[] steps(Image2D A, Image2D B, Image2D C, Image2D D) {
        Step[] steps = new Step[2];
        // pass 1 -> framebuffer: (A * B)
        {
            Appearance appearance = new Appearance();
            appearance.setTexture(0, texture(B, Texture2D.FUNC_REPLACE));
            appearance.setTexture(1, texture(A, Texture2D.FUNC_MODULATE));
            CompositingMode compositing = new CompositingMode();
            compositing.setBlending(CompositingMode.REPLACE);
            compositing.setDepthTestEnable(false);
            compositing.setDepthWriteEnable(false);
            appearance.setCompositingMode(compositing);
            steps[0] = new Step(appearance, null, false, 0xFFFFFFFF, 0.0f);
        }
        // pass 2 -> framebuffer: (((A * B) * C) * D)
        {
            Appearance appearance = new Appearance();
            appearance.setTexture(0, texture(D, Texture2D.FUNC_REPLACE));
            appearance.setTexture(1, texture(C, Texture2D.FUNC_MODULATE));
            CompositingMode compositing = new CompositingMode();
            compositing.setBlending(CompositingMode.MODULATE);
            compositing.setDepthTestEnable(false);
            compositing.setDepthWriteEnable(false);
            appearance.setCompositingMode(compositing);
            steps[1] = new Step(appearance, null, false, 0xFFFFFFFF, 0.0f);
        }
        return steps;
    }
}
