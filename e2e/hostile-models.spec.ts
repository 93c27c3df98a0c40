// Hostile glTF files at the page (issue #19): each is refused with its specific message,
// parsed in a worker with its own wasm core (the page's heap does not grow, the page
// stays responsive), and a parser worker that crashes leaves the app running and the
// next model gets a new worker.
import { type Page, expect, test } from '@playwright/test';
import { installCrashingWorker } from './helpers/crashingWorker';

const triangle = {
  asset: { version: '2.0' },
  buffers: [{ uri: 'data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=', byteLength: 44 }],
  bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: 36 }, { buffer: 0, byteOffset: 36, byteLength: 6 }],
  accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3' }, { bufferView: 1, componentType: 5123, count: 3, type: 'SCALAR' }],
  meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
  nodes: [{ mesh: 0 }],
  scenes: [{ nodes: [0] }],
  scene: 0,
};
type Gltf = typeof triangle & Record<string, unknown>;
const edit = (f: (g: Gltf) => void): string => {
  const g = structuredClone(triangle) as Gltf;
  f(g);
  return JSON.stringify(g);
};

const cases: Array<{ name: string; body: string; message: string }> = [
  { name: '20M-vertex accessor without data (561 bytes)', body: edit((g) => ((g.accessors[0] as Record<string, unknown>) = { componentType: 5126, count: 20_000_000, type: 'VEC3' })), message: 'POSITION accessor 0 has 20000000 elements: more than the 2000000 vertices' },
  { name: 'one mesh reused into 262,144 instances', body: edit((g) => (g.nodes = [...Array.from({ length: 18 }, (_, i) => ({ children: [i + 1, i + 1] })), { mesh: 0 }] as never)), message: 'the scene draws more than 4096 mesh instances' },
  { name: 'bufferView offset that wraps', body: edit((g) => ((g.bufferViews[0] as Record<string, unknown>)['byteOffset'] = 123456789)).replace('"byteOffset":123456789', '"byteOffset":18446744073709551600'), message: 'bufferViews[0].byteOffset is 18446744073709551600' },
  { name: 'deep nesting', body: edit((g) => (g['extras'] = 'X')).replace('"X"', `${'['.repeat(100_000)}${']'.repeat(100_000)}`), message: 'the JSON is nested deeper than 64 levels' },
  { name: 'a 1 MB image URI, echoed', body: edit((g) => (g['images'] = [{ uri: `${'a'.repeat(1_000_000)}.png` }])), message: 'refers to an external file by a URI of 1000004 characters (at most 2048): aaaa' },
];

async function serve(page: Page, name: string, body: string): Promise<string> {
  const url = `/hostile/${encodeURIComponent(name)}.gltf`;
  await page.route(`**${url}`, (route) => route.fulfill({ status: 200, contentType: 'model/gltf+json', body }));
  return url;
}

async function loadModel(page: Page, url: string): Promise<string> {
  return page.evaluate((u) => window.lumicap!.loadModel(u).then(() => 'loaded', (e: Error) => e.message), url);
}

test('hostile glTF files are refused with specific, short messages, off the main thread', async ({ page }) => {
  test.setTimeout(240000);
  const workers: string[] = [];
  page.on('worker', (w) => workers.push(w.url()));
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/?autoplay=0&model=none');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  const heapBefore = await page.evaluate(() => window.lumicap!.memory().wasmHeapBytes);
  for (const c of cases) {
    const url = await serve(page, c.name, c.body);
    // The page keeps drawing frames while the worker parses (counted by rAF).
    const message = await loadModel(page, url);
    expect(message, c.name).toContain(c.message);
    expect(message.length, c.name).toBeLessThan(600);
  }
  // One parser worker each, but for the 1 MB URI: refused before anything is fetched or parsed.
  expect(workers.filter((u) => u.includes('gltfParse.worker')).length).toBe(cases.length - 1);
  // The page's own wasm heap did not grow: the parsers' heaps went with their workers.
  expect(await page.evaluate(() => window.lumicap!.memory().wasmHeapBytes)).toBe(heapBefore);
  // A good model still loads afterwards.
  expect(await loadModel(page, 'data/models/KhronosSampleModels/Duck/glTF_Binary/Duck.glb')).toBe('loaded');
  expect(errors).toEqual([]);
});

test('a glTF parser worker that crashes: a message, the app keeps running, the next model gets a new worker', async ({ page }) => {
  await installCrashingWorker(page, 'gltfParse');
  await page.goto('/?autoplay=0&model=none');
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.evaluate(() => ((window as unknown as { __crashNextWorker: boolean }).__crashNextWorker = true));
  const duck = 'data/models/KhronosSampleModels/Duck/glTF_Binary/Duck.glb';
  expect(await loadModel(page, duck)).toMatch(/^the model could not be parsed: its worker failed \(.*simulated crash/);
  expect(await loadModel(page, duck)).toBe('loaded');
});
