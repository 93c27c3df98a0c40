// Play/pause, seek, speed, loop, file picker and drag-and-drop for the session player.
import type { SessionPlayer } from '../sources/sessionPlayer';

export interface ControlElements {
  play: HTMLButtonElement;
  seek: HTMLInputElement;
  speed: HTMLSelectElement;
  loop: HTMLInputElement;
  file: HTMLInputElement;
  dropHint: HTMLElement;
}

export function bindPlayerControls(el: ControlElements, getPlayer: () => SessionPlayer | null, openFile: (file: File) => void): void {
  el.play.addEventListener('click', () => {
    const p = getPlayer();
    if (!p) return;
    if (p.isPlaying) p.pause();
    else p.play();
    el.play.textContent = p.isPlaying ? 'Pause' : 'Play';
  });
  el.seek.addEventListener('input', () => void getPlayer()?.seek(Number(el.seek.value)));
  el.speed.addEventListener('change', () => {
    const p = getPlayer();
    if (p) p.speed = el.speed.value === 'max' ? 'max' : Number(el.speed.value);
  });
  el.loop.addEventListener('change', () => {
    const p = getPlayer();
    if (p) p.loop = el.loop.checked;
  });
  el.file.addEventListener('change', () => {
    const f = el.file.files?.[0];
    if (f) openFile(f);
    el.file.value = '';
  });
  // Drag and drop anywhere on the page.
  const show = (on: boolean) => (el.dropHint.hidden = !on);
  window.addEventListener('dragover', (e) => {
    e.preventDefault();
    show(true);
  });
  window.addEventListener('dragleave', (e) => {
    if (e.relatedTarget === null) show(false);
  });
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    show(false);
    const f = e.dataTransfer?.files[0];
    if (f) openFile(f);
  });
}
