package javax.microedition.m3g;

/** The part of M3G 1.1's Fog the emitted plans use, with its constants' values. */
public class Fog {
    public static final int EXPONENTIAL = 80;
    public static final int LINEAR = 81;

    private int mode = LINEAR;
    private float near = 0.0f;
    private float far = 1.0f;
    private float density = 1.0f;
    private int color = 0;

    public void setMode(int mode) {
        if (mode != EXPONENTIAL && mode != LINEAR) throw new IllegalArgumentException("mode");
        this.mode = mode;
    }
    public int getMode() { return mode; }
    public void setLinear(float near, float far) {
        this.near = near;
        this.far = far;
    }
    public float getNearDistance() { return near; }
    public float getFarDistance() { return far; }
    public void setDensity(float density) {
        if (density < 0.0f) throw new IllegalArgumentException("density");
        this.density = density;
    }
    public float getDensity() { return density; }
    public void setColor(int RGB) { color = RGB & 0xFFFFFF; }
    public int getColor() { return color; }
}
