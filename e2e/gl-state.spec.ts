// The GL state a pass saves and restores is read without a round trip to the GPU process:
// the blend state, depth function and clear colour from a client-side copy that wraps the
// context's setters (web/src/gpu/glStateMirror.ts). The copy is checked against the
// context's own getParameter (the slow, obviously right answer) after valid and refused
// calls and across a lost and restored context, and a pass is checked to leave every
// value it touches as it found it.
import { expect, test } from '@playwright/test';
import { openLab } from './helpers/lab';

test('the mirrored blend, depth and clear state equals getParameter, through refused calls and a context restore', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(async () => {
    const { blocks: lab } = window.lumicapLab!;
    // A context of its own: this test loses it on purpose.
    const canvas = document.body.appendChild(document.createElement('canvas'));
    canvas.width = canvas.height = 4;
    const gl = canvas.getContext('webgl2')!;
    const real = () => ({
      blend: {
        equationRgb: gl.getParameter(gl.BLEND_EQUATION_RGB), equationAlpha: gl.getParameter(gl.BLEND_EQUATION_ALPHA),
        srcRgb: gl.getParameter(gl.BLEND_SRC_RGB), dstRgb: gl.getParameter(gl.BLEND_DST_RGB),
        srcAlpha: gl.getParameter(gl.BLEND_SRC_ALPHA), dstAlpha: gl.getParameter(gl.BLEND_DST_ALPHA),
      },
      depthFunc: gl.getParameter(gl.DEPTH_FUNC),
      clearColor: Array.from(gl.getParameter(gl.COLOR_CLEAR_VALUE) as Float32Array),
    });
    const mirror = () => JSON.parse(JSON.stringify(lab.mirroredState(gl)));
    const steps: Array<{ step: string; mirror: unknown; real: unknown }> = [];
    const check = (step: string) => steps.push({ step, mirror: mirror(), real: real() });
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA); // before the first read: the first read queries
    check('set before the first read');
    gl.blendEquationSeparate(gl.FUNC_SUBTRACT, gl.MAX);
    gl.blendFuncSeparate(gl.DST_COLOR, gl.ONE, gl.SRC_ALPHA_SATURATE, gl.CONSTANT_ALPHA);
    gl.blendFuncSeparate(gl.DST_COLOR, gl.SRC_ALPHA_SATURATE, gl.SRC_ALPHA_SATURATE, gl.CONSTANT_ALPHA); // a destination too, in WebGL 2
    gl.depthFunc(gl.GEQUAL);
    gl.clearColor(0.25, 0.5, 0.75, 1);
    check('separate setters');
    gl.blendEquation(gl.MIN);
    gl.blendFunc(gl.ONE, gl.DST_ALPHA);
    gl.clearColor(0.1, 0.2, 0.3, 0.4); // not exact in float32: the copy must hold what the context holds
    check('combined setters');
    // Refused: unknown enums, a constant colour with a constant alpha factor (each call's error read at once).
    const errors: number[] = [];
    const refused = (call: () => void) => (call(), errors.push(gl.getError()));
    refused(() => gl.blendEquation(0x1234));
    refused(() => gl.blendFunc(gl.CONSTANT_COLOR, gl.CONSTANT_ALPHA));
    refused(() => gl.blendFuncSeparate(gl.ONE, 0x1234, gl.ONE, gl.ONE));
    refused(() => gl.blendFuncSeparate(gl.ONE_MINUS_CONSTANT_ALPHA, gl.CONSTANT_COLOR, gl.ONE, gl.ONE));
    refused(() => gl.depthFunc(0x1234));
    check('refused calls');
    // Accepted: the constant pair on the alpha factors only (WebGL refuses it on RGB only); a clear colour outside 0..1.
    gl.blendFuncSeparate(gl.ONE, gl.ZERO, gl.CONSTANT_COLOR, gl.CONSTANT_ALPHA);
    gl.clearColor(1.5, -1, 0.5, 2);
    check('an alpha-only constant pair, a clear colour outside 0..1');
    const lose = gl.getExtension('WEBGL_lose_context')!;
    const restored = new Promise<void>((resolve) => gl.canvas.addEventListener('webglcontextrestored', () => resolve(), { once: true }));
    const lost = new Promise<void>((resolve) => gl.canvas.addEventListener('webglcontextlost', (e) => (e.preventDefault(), resolve()), { once: true }));
    lose.loseContext();
    await lost;
    gl.blendFunc(gl.DST_COLOR, gl.DST_ALPHA); // while lost: no effect on the restored context
    // The browser allows a restore only once the loss event's dispatch has returned, after its microtasks.
    await new Promise((resolve) => setTimeout(resolve, 0));
    const whileLost = mirror();
    lose.restoreContext();
    await restored;
    check('after a restore (GL defaults again)');
    gl.blendFunc(gl.ZERO, gl.SRC_COLOR);
    check('set after the restore');
    canvas.remove();
    return { steps, errors, whileLost, gl: { ONE: gl.ONE, SRC_ALPHA: gl.SRC_ALPHA, FUNC_ADD: gl.FUNC_ADD, ZERO: gl.ZERO, LESS: gl.LESS } };
  });
  for (const s of r.steps) expect(s.mirror, s.step).toEqual(s.real);
  const defaults = { blend: { equationRgb: r.gl.FUNC_ADD, equationAlpha: r.gl.FUNC_ADD, srcRgb: r.gl.ONE, dstRgb: r.gl.ZERO, srcAlpha: r.gl.ONE, dstAlpha: r.gl.ZERO }, depthFunc: r.gl.LESS, clearColor: [0, 0, 0, 0] };
  // The calls changed the state (the comparisons could fail), each refused call was refused,
  // and the restore brought GL's defaults back (not the state before the loss).
  expect((r.steps[1]!.real as { depthFunc: number }).depthFunc).not.toBe(r.gl.LESS);
  expect(r.steps[2]!.real).not.toEqual(defaults);
  expect(r.errors.every((e) => e !== 0)).toBe(true);
  expect(r.errors).toHaveLength(5);
  expect(r.steps[5]!.real).toEqual(defaults);
  expect(r.whileLost).toEqual(defaults);
});

test('a pass leaves every value it saves as it found it', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(() => {
    const { gl, blocks: lab } = window.lumicapLab!;
    const snapshot = () => ({
      draw: gl.getParameter(gl.DRAW_FRAMEBUFFER_BINDING), read: gl.getParameter(gl.READ_FRAMEBUFFER_BINDING),
      viewport: Array.from(gl.getParameter(gl.VIEWPORT) as Int32Array), program: gl.getParameter(gl.CURRENT_PROGRAM),
      vao: gl.getParameter(gl.VERTEX_ARRAY_BINDING), active: gl.getParameter(gl.ACTIVE_TEXTURE),
      blendOn: gl.isEnabled(gl.BLEND), depthOn: gl.isEnabled(gl.DEPTH_TEST), cullOn: gl.isEnabled(gl.CULL_FACE),
      blend: [gl.BLEND_EQUATION_RGB, gl.BLEND_EQUATION_ALPHA, gl.BLEND_SRC_RGB, gl.BLEND_DST_RGB, gl.BLEND_SRC_ALPHA, gl.BLEND_DST_ALPHA].map((p) => gl.getParameter(p)),
      depthFunc: gl.getParameter(gl.DEPTH_FUNC),
      unit2: (gl.activeTexture(gl.TEXTURE2), gl.getParameter(gl.TEXTURE_BINDING_2D)),
      restoreActive: gl.activeTexture(gl.TEXTURE1),
    });
    lab.mirroredState(gl); // the copy in place first, so the setters below go through it
    const fb = gl.createFramebuffer();
    const tex = gl.createTexture();
    gl.activeTexture(gl.TEXTURE2);
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.activeTexture(gl.TEXTURE1);
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(3, 4, 50, 60);
    gl.enable(gl.BLEND);
    gl.blendEquationSeparate(gl.FUNC_REVERSE_SUBTRACT, gl.MAX);
    gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.DST_ALPHA, gl.ZERO);
    gl.depthFunc(gl.GREATER);
    gl.enable(gl.CULL_FACE);
    const before = snapshot();
    let inside: ReturnType<typeof snapshot> | null = null;
    lab.withPassState(gl, { blend: lab.ADDITIVE_BLEND(gl), depthTest: true, cullFace: false, textureUnits: [2] }, () => {
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      gl.viewport(0, 0, 8, 8);
      gl.activeTexture(gl.TEXTURE2);
      gl.bindTexture(gl.TEXTURE_2D, null);
      inside = snapshot();
    });
    const after = snapshot();
    gl.deleteFramebuffer(fb);
    gl.deleteTexture(tex);
    gl.disable(gl.BLEND);
    gl.disable(gl.CULL_FACE);
    gl.depthFunc(gl.LESS);
    gl.blendEquation(gl.FUNC_ADD);
    gl.blendFunc(gl.ONE, gl.ZERO);
    // Objects by identity (JSON would print every binding as {}), values by value.
    const differing = (a: Record<string, unknown>, b: Record<string, unknown>) =>
      Object.keys(a).filter((k) => (typeof a[k] === 'object' && a[k] !== null && !Array.isArray(a[k]) ? a[k] !== b[k] : JSON.stringify(a[k]) !== JSON.stringify(b[k])));
    return { afterDiffers: differing(before, after), insideDiffers: differing(before, inside!), boundBefore: before.draw === null && before.unit2 === tex };
  });
  expect(r.afterDiffers).toEqual([]);
  // The pass did change them (the comparison can fail), bindings included.
  expect(r.insideDiffers).toEqual(expect.arrayContaining(['draw', 'read', 'viewport', 'blend', 'depthFunc', 'depthOn', 'cullOn', 'unit2']));
  expect(r.boundBefore).toBe(true);
});

test('a program checks compile status only after a failed link, and still names the shader that failed', async ({ page }) => {
  await openLab(page);
  const r = await page.evaluate(() => {
    const { gl, blocks: lab } = window.lumicapLab!;
    const vs = '#version 300 es\nvoid main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }';
    const good = '#version 300 es\nprecision highp float;\nout vec4 o;\nvoid main() { o = vec4(1.0); }';
    const bad = '#version 300 es\nprecision highp float;\nout vec4 o;\nvoid main() { o = vec4(undeclaredName); }';
    let statusQueries = 0;
    const getShaderParameter = gl.getShaderParameter.bind(gl);
    (gl as unknown as { getShaderParameter: unknown }).getShaderParameter = (s: WebGLShader, p: number) => (statusQueries++, getShaderParameter(s, p));
    const ok = new lab.Program(gl, vs, good, 'good');
    const queriesForGood = statusQueries;
    let message = '';
    try {
      new lab.Program(gl, vs, bad, 'bad');
    } catch (e) {
      message = `${(e as Error).name}: ${(e as Error).message}`;
    }
    (gl as unknown as { getShaderParameter: unknown }).getShaderParameter = getShaderParameter;
    ok.dispose();
    return { queriesForGood, message };
  });
  expect(r.queriesForGood).toBe(0);
  expect(r.message).toMatch(/^ShaderError: bad\.frag failed to compile:\n.*undeclaredName/s);
});
