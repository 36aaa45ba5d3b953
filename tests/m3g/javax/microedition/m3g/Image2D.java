package javax.microedition.m3g;

/** The part of M3G 1.1's Image2D the emitted plans use, with its constants' values. */
public class Image2D {
    public static final int ALPHA = 96;
    public static final int LUMINANCE = 97;
    public static final int LUMINANCE_ALPHA = 98;
    public static final int RGB = 99;
    public static final int RGBA = 100;

    private final int format;
    private final int width;
    private final int height;

    public Image2D(int format, int width, int height) {
        this.format = format;
        this.width = width;
        this.height = height;
    }

    public int getFormat() { return format; }
    public int getWidth() { return width; }
    public int getHeight() { return height; }
}
