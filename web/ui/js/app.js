// The eyesim browser clinic: boot, catalogue, hash router.

import { api } from './api.js';
import { parseRoute } from './route.js';
import { status } from './dom.js';
import { patientsPage } from './pages/patients.js';
import { patientPage } from './pages/patient.js';
import { teachPage } from './pages/teach.js';

const main = document.getElementById('main');
let catalogue = null;  // the promise of GET /api/catalogue, asked for once
let current = null;   // {dispose()} of the page shown

export function getCatalogue() {
  if (!catalogue) catalogue = api.catalogue().catch(e => { catalogue = null; throw e; });
  return catalogue;
}

async function show() {
  const route = parseRoute();
  const key = route.page + '/' + (route.arg || '');
  // Within the same patient page, URL changes made by the page itself are not navigations.
  if (current && current.key === key && current.accepts && current.accepts(route)) return;
  if (current && current.beforeLeave && !current.beforeLeave()) return;
  current?.dispose?.();
  current = null;
  for (const a of document.querySelectorAll('nav a'))
    a.toggleAttribute('aria-current', a.dataset.page === route.page || (a.dataset.page === 'patients' && route.page === 'patient'));
  const pages = { patients: patientsPage, patient: patientPage, teach: teachPage };
  const page = pages[route.page] || patientsPage;
  // The unfiltered list the server rendered into index.html (its first view, hidden on any other
  // first page by index.html) stays for the list page to adopt; anything else is cleared.
  const served = route.page === 'patients' && !(route.params.q || '').trim() ? main.querySelector(':scope > .first-view') : null;
  // (not replaceChildren(served): taking the list out and in again would build its layout anew)
  for (const node of [...main.childNodes]) if (node !== served) node.remove();
  delete document.documentElement.dataset.first;   // index.html's first view is this page's now
  try {
    // The list needs the catalogue only for its "new patient" dialog: it is shown without waiting.
    const cat = page === patientsPage ? getCatalogue() : await getCatalogue();
    current = await page(main, route, cat);
    if (current) current.key = key;
    // The first page took its answers started by index.html; any other would be stale later on.
    window.__eyesimBoot = null;
    if (!performance.getEntriesByName('eyesim-first-page').length) performance.mark('eyesim-first-page');
    main.focus({ preventScroll: true });
  } catch (e) {
    window.__eyesimBoot = null;
    status(e.message, 'error');
    main.append(Object.assign(document.createElement('p'), { className: 'error', textContent: e.message }));
  }
}

let started = false;
function start() {
  if (started) return;
  started = true;
  show();
}
window.addEventListener('hashchange', () => (started ? show() : start()));
window.addEventListener('beforeunload', ev => {
  if (current?.isDirty?.()) { ev.preventDefault(); ev.returnValue = ''; }
});
if (!location.hash) history.replaceState(null, '', '#/patients');
// The list page's rows came with index.html: the app takes them over once they are on the screen
// (after the next frame), so that its work is not in the way of their first paint.
if (document.documentElement.dataset.first === 'list' && !document.hidden) requestAnimationFrame(() => setTimeout(start, 0));
else start();
