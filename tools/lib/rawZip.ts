// A zip writer that writes what it is told, including what a real zip tool never
// would: central records that share one local entry (overlap), declared sizes that
// lie, names without the UTF-8 flag. For the hostile-session corpus and its tests.
import { crc32 } from 'node:zlib';

export interface RawEntry {
  /** The name's bytes as stored (a string is written as UTF-8). */
  name: string | Uint8Array;
  /** Set general purpose bit 11 (the name is UTF-8); default: true when the name is a non-ASCII string. */
  utf8Flag?: boolean;
  /** 0 stored, 8 deflated: `data` is already in that form. */
  method?: 0 | 8;
  data: Uint8Array;
  /** The uncompressed size declared in the headers (default: data's length, right for stored). */
  declaredSize?: number;
  /** Instead of its own local entry, point the central record at entry `sharesLocalOf`'s. */
  sharesLocalOf?: number;
}

export function rawZip(entries: RawEntry[]): Uint8Array {
  const parts: Uint8Array[] = [];
  let offset = 0;
  const push = (b: Uint8Array) => (parts.push(b), (offset += b.length));
  const u16 = (v: number) => new Uint8Array([v & 0xff, (v >>> 8) & 0xff]);
  const u32 = (v: number) => new Uint8Array([v & 0xff, (v >>> 8) & 0xff, (v >>> 16) & 0xff, (v >>> 24) & 0xff]);
  const cat = (...b: Uint8Array[]) => {
    const out = new Uint8Array(b.reduce((n, x) => n + x.length, 0));
    let o = 0;
    for (const x of b) out.set(x, o), (o += x.length);
    return out;
  };
  const meta = entries.map((e) => {
    const name = typeof e.name === 'string' ? new TextEncoder().encode(e.name) : e.name;
    const utf8 = e.utf8Flag ?? (typeof e.name === 'string' && /[^\x00-\x7f]/.test(e.name));
    return { name, flags: utf8 ? 0x800 : 0, method: e.method ?? 0, crc: crc32(e.data) >>> 0, size: e.data.length, declared: e.declaredSize ?? e.data.length, local: -1 };
  });
  entries.forEach((e, i) => {
    if (e.sharesLocalOf !== undefined) return;
    const m = meta[i]!;
    m.local = offset;
    push(cat(u32(0x04034b50), u16(20), u16(m.flags), u16(m.method), u16(0), u16(0), u32(m.crc), u32(m.size), u32(m.declared), u16(m.name.length), u16(0), m.name));
    push(e.data);
  });
  entries.forEach((e, i) => {
    if (e.sharesLocalOf !== undefined) {
      const shared = meta[e.sharesLocalOf]!;
      Object.assign(meta[i]!, { local: shared.local, crc: shared.crc, size: shared.size, method: shared.method });
    }
  });
  const centralStart = offset;
  for (const m of meta) {
    push(cat(u32(0x02014b50), u16(20), u16(20), u16(m.flags), u16(m.method), u16(0), u16(0), u32(m.crc), u32(m.size), u32(m.declared), u16(m.name.length), u16(0), u16(0), u16(0), u16(0), u32(0), u32(m.local), m.name));
  }
  const centralSize = offset - centralStart;
  push(cat(u32(0x06054b50), u16(0), u16(0), u16(meta.length), u16(meta.length), u32(centralSize), u32(centralStart), u16(0)));
  return cat(...parts);
}
