// Untrusted text (names, URLs, values from a file) in messages: clipped, so a 50 MB
// string in a file is not echoed as a 50-million-character error on the page.
export const MAX_MESSAGE_CHARS = 400;

/** At most `chars` characters, "..." marking a cut (never splits a surrogate pair). */
export function clipText(s: string, chars: number): string {
  if (s.length <= chars) return s;
  let n = Math.max(0, chars - 3);
  if (n > 0 && /[\uD800-\uDBFF]/.test(s[n - 1]!)) n--;
  return `${s.slice(0, n)}...`;
}

/** A value from a file, for a message: strings quoted and clipped, others by kind only
 * (never JSON.stringify of untrusted objects: deep nesting overflows the stack). */
export function describeValue(v: unknown, chars = 60): string {
  if (typeof v === 'string') return JSON.stringify(clipText(v, chars));
  if (typeof v === 'number' || typeof v === 'boolean' || v === null || v === undefined) return String(v);
  return Array.isArray(v) ? `an array of ${v.length}` : `an ${typeof v}`;
}
