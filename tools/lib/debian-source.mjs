// Debian source packages (opencv, zlib, draco) through apt's ordinary client.
// Needs a deb-src entry: we add one in a sources file of our own, built from the
// machine's own configured deb mirrors, so no host name is hard-coded here.
import fs from 'node:fs';
import path from 'node:path';
import { StepError, run } from './common.mjs';

const OUR_SOURCES_FILE = '/etc/apt/sources.list.d/lumicap-deb-src.sources';

function codename() {
  const osRelease = fs.readFileSync('/etc/os-release', 'utf8');
  const m = osRelease.match(/^VERSION_CODENAME=(\S+)/m);
  if (!m) throw new StepError('cannot read VERSION_CODENAME from /etc/os-release (expected Debian 12 "bookworm")');
  return m[1].replace(/"/g, '');
}

/** The deb822 stanzas (and one-line entries) of the machine's Debian binary archives for this release. */
function debianDebStanzas(release) {
  const stanzas = [];
  const dir = '/etc/apt/sources.list.d';
  const files = fs.existsSync(dir) ? fs.readdirSync(dir).map((f) => path.join(dir, f)) : [];
  for (const file of files) {
    if (!file.endsWith('.sources') || file === OUR_SOURCES_FILE) continue;
    for (const block of fs.readFileSync(file, 'utf8').split(/\n\s*\n/)) {
      const field = (name) => (block.match(new RegExp(`^${name}:\\s*(.+)$`, 'mi')) || [])[1]?.trim();
      const types = field('Types') || '';
      const suites = (field('Suites') || '').split(/\s+/);
      if (!types.split(/\s+/).includes('deb')) continue;
      // The security archive serves no source packages here (404), so it is left out.
      const wanted = suites.filter((s) => s === release || s === `${release}-updates`);
      if (wanted.length === 0) continue;
      stanzas.push({ uris: field('URIs'), suites: wanted.join(' '), components: field('Components') || 'main', signedBy: field('Signed-By') });
    }
  }
  const list = ['/etc/apt/sources.list', ...files.filter((f) => f.endsWith('.list'))];
  for (const file of list) {
    if (!fs.existsSync(file)) continue;
    for (const line of fs.readFileSync(file, 'utf8').split('\n')) {
      const m = line.match(/^deb\s+(?:\[[^\]]*\]\s+)?(\S+)\s+(\S+)\s+(.+)$/);
      if (m && (m[2] === release || m[2] === `${release}-updates`)) {
        stanzas.push({ uris: m[1], suites: m[2], components: m[3].trim(), signedBy: undefined });
      }
    }
  }
  return stanzas;
}

let aptUpdatedForSources = false;

/** Makes sure apt knows source packages; writes our deb-src file once and runs apt-get update. */
export function ensureDebSrc() {
  if (aptUpdatedForSources) return;
  const release = codename();
  if (!fs.existsSync(OUR_SOURCES_FILE)) {
    const stanzas = debianDebStanzas(release);
    if (stanzas.length === 0) throw new StepError(`no Debian '${release}' deb entries found in /etc/apt to derive a deb-src entry from`);
    const text = stanzas
      .map((s) => [`Types: deb-src`, `URIs: ${s.uris}`, `Suites: ${s.suites}`, `Components: ${s.components}`, s.signedBy ? `Signed-By: ${s.signedBy}` : null].filter(Boolean).join('\n'))
      .join('\n\n');
    fs.writeFileSync(OUR_SOURCES_FILE, `# Added by lumicap set-up: source packages for the WebAssembly builds and assets.\n${text}\n`);
    run('apt-get', ['update', '-q']);
  } else {
    // Our entry exists but the source index may be missing (fresh machine image with the file copied).
    const r = run('sh', ['-c', 'apt-cache showsrc zlib 2>/dev/null | head -1 || true']);
    if (!r.trim()) run('apt-get', ['update', '-q']);
  }
  aptUpdatedForSources = true;
}

/**
 * Downloads (once) a Debian source package into destDir and unpacks it.
 * Returns { version, dir } where dir is the unpacked source tree.
 */
export function debianSource(pkg, destDir, { unpack = true } = {}) {
  fs.mkdirSync(destDir, { recursive: true });
  let dsc = fs.readdirSync(destDir).find((f) => f.startsWith(`${pkg}_`) && f.endsWith('.dsc'));
  if (!dsc) {
    ensureDebSrc();
    try {
      run('apt-get', ['source', '--download-only', '-q', pkg], { cwd: destDir });
    } catch (e) {
      throw new StepError(`could not download Debian source package '${pkg}' (is the Debian archive reachable?): ${e.message}`);
    }
    dsc = fs.readdirSync(destDir).find((f) => f.startsWith(`${pkg}_`) && f.endsWith('.dsc'));
    if (!dsc) throw new StepError(`apt-get source gave no .dsc for '${pkg}'`);
  }
  const version = dsc.slice(pkg.length + 1, -4);
  const dir = path.join(destDir, `${pkg}-src`);
  if (unpack && !fs.existsSync(path.join(dir, '.unpacked'))) {
    fs.rmSync(dir, { recursive: true, force: true });
    run('dpkg-source', ['--no-check', '-x', dsc, dir], { cwd: destDir });
    fs.writeFileSync(path.join(dir, '.unpacked'), version);
  }
  return { version, dir, files: fs.readdirSync(destDir).map((f) => path.join(destDir, f)) };
}
