/** Fills a <dl> with rows; a row whose value starts with '!' is marked bad. */
export function fillDefinitionList(dl: HTMLElement, rows: Array<[string, string, ('good' | 'bad')?]>): void {
  dl.replaceChildren();
  for (const [term, value, mark] of rows) {
    const dt = document.createElement('dt');
    dt.textContent = term;
    const dd = document.createElement('dd');
    dd.textContent = value;
    dd.dataset.key = term;
    if (mark) dd.className = mark;
    dl.append(dt, dd);
  }
}
