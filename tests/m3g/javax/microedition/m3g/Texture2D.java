package javax.microedition.m3g;

/** The part of M3G 1.1's Texture2D the emitted plans use, with its constants' values. */
public class Texture2D {
    public static final int FILTER_BASE_LEVEL = 208;
    public static final int FILTER_LINEAR = 209;
    public static final int FILTER_NEAREST = 210;
    public static final int FUNC_ADD = 224;
    public static final int FUNC_BLEND = 225;
    public static final int FUNC_DECAL = 226;
    public static final int FUNC_MODULATE = 227;
    public static final int FUNC_REPLACE = 228;
    public static final int WRAP_CLAMP = 240;
    public static final int WRAP_REPEAT = 241;

    private final Image2D image;
    private int blending = FUNC_MODULATE;
    private int blendColor = 0;
    private int levelFilter = FILTER_BASE_LEVEL;
    private int imageFilter = FILTER_NEAREST;
    private int wrapS = WRAP_REPEAT;
    private int wrapT = WRAP_REPEAT;

    public Texture2D(Image2D image) {
        if (image == null) throw new NullPointerException("image");
        this.image = image;
    }

    public Image2D getImage() { return image; }
    public void setBlending(int func) {
        if (func < FUNC_ADD || func > FUNC_REPLACE) throw new IllegalArgumentException("func");
        blending = func;
    }
    public int getBlending() { return blending; }
    public void setBlendColor(int RGB) { blendColor = RGB & 0xFFFFFF; }
    public int getBlendColor() { return blendColor; }
    public void setFiltering(int levelFilter, int imageFilter) {
        this.levelFilter = levelFilter;
        this.imageFilter = imageFilter;
    }
    public int getLevelFilter() { return levelFilter; }
    public int getImageFilter() { return imageFilter; }
    public void setWrapping(int wrapS, int wrapT) {
        this.wrapS = wrapS;
        this.wrapT = wrapT;
    }
    public int getWrappingS() { return wrapS; }
    public int getWrappingT() { return wrapT; }
}
