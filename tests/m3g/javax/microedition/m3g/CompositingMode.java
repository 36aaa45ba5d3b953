package javax.microedition.m3g;

/** The part of M3G 1.1's CompositingMode the emitted plans use, with its constants' values. */
public class CompositingMode {
    public static final int ALPHA = 64;
    public static final int ALPHA_ADD = 65;
    public static final int MODULATE = 66;
    public static final int MODULATE_X2 = 67;
    public static final int REPLACE = 68;

    private int blending = REPLACE;
    private float alphaThreshold = 0.0f;
    private boolean depthTest = true;
    private boolean depthWrite = true;
    private boolean colorWrite = true;
    private boolean alphaWrite = true;
    private float offsetFactor = 0.0f;
    private float offsetUnits = 0.0f;

    public void setBlending(int mode) {
        if (mode < ALPHA || mode > REPLACE) throw new IllegalArgumentException("mode");
        blending = mode;
    }
    public int getBlending() { return blending; }
    public void setAlphaThreshold(float threshold) {
        if (!(threshold >= 0.0f && threshold <= 1.0f)) throw new IllegalArgumentException("threshold");
        alphaThreshold = threshold;
    }
    public float getAlphaThreshold() { return alphaThreshold; }
    public void setDepthTestEnable(boolean enable) { depthTest = enable; }
    public boolean isDepthTestEnabled() { return depthTest; }
    public void setDepthWriteEnable(boolean enable) { depthWrite = enable; }
    public boolean isDepthWriteEnabled() { return depthWrite; }
    public void setColorWriteEnable(boolean enable) { colorWrite = enable; }
    public boolean isColorWriteEnabled() { return colorWrite; }
    public void setAlphaWriteEnable(boolean enable) { alphaWrite = enable; }
    public boolean isAlphaWriteEnabled() { return alphaWrite; }
    public void setDepthOffset(float factor, float units) {
        offsetFactor = factor;
        offsetUnits = units;
    }
    public float getDepthOffsetFactor() { return offsetFactor; }
    public float getDepthOffsetUnits() { return offsetUnits; }
}
