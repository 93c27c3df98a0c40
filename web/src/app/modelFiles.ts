// A glTF model from the user's own files (the page's "Open model…"): one .glb, or one
// .gltf with the buffers and images its JSON names, chosen together. They are served to
// the loader as URLs of a private origin, so external URIs resolve and are checked as
// they are for a model on the web (gltfAsset.ts).
import { type Fetcher, GltfError } from '../render/gltfAsset';

/** The origin the chosen files are given (never fetched: the fetcher answers). */
const FILES_ORIGIN = 'https://user-files.lumicap.invalid/';

export interface ModelFiles {
  url: string;
  pageUrl: string;
  fetcher: Fetcher;
}

export function modelFromFiles(files: readonly File[]): ModelFiles {
  const mains = files.filter((f) => /\.(glb|gltf)$/i.test(f.name));
  if (mains.length !== 1) throw new GltfError(mains.length === 0 ? 'choose a .glb, or a .gltf with its .bin and image files' : `choose one model at a time (${mains.length} .glb / .gltf files were chosen)`);
  const byName = new Map(files.map((f) => [f.name, f]));
  const fetcher: Fetcher = async (url) => {
    const name = decodeURIComponent(new URL(url).pathname.slice(1));
    const file = byName.get(name) ?? byName.get(name.split('/').pop() ?? name); // chosen files carry no folders
    if (!file) throw new GltfError(`the model refers to ${name}, which was not among the chosen files (choose the .gltf together with its .bin and images)`);
    return new Uint8Array(await file.arrayBuffer());
  };
  return { url: FILES_ORIGIN + encodeURIComponent(mains[0]!.name), pageUrl: FILES_ORIGIN, fetcher };
}
