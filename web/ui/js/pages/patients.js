// #/patients: the store's patients with search; open, duplicate, delete, new from a template.

import { api } from '../api.js';
import { h, status } from '../dom.js';
import { routeHash } from '../route.js';
import { newItem } from '../editors.js';

const ID_RE = /^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$/;

function uniqueId(base, taken) {
  let id = base, n = 2;
  while (taken.has(id)) id = `${base}-${n++}`;
  return id;
}

/** The "new patient / duplicate" dialog. Resolves to {id, template} or null. */
function patientDialog({ title, templates, template, id, taken }) {
  return new Promise(resolve => {
    const idIn = h('input', { type: 'text', name: 'id', value: id, required: true, pattern: ID_RE.source, 'aria-describedby': 'id-help' });
    const nameIn = h('input', { type: 'text', name: 'name', placeholder: '(keep the template\'s name)' });
    const sel = templates && h('select', { name: 'template' }, templates.map(t =>
      h('option', { value: t.key, selected: t.key === template }, t.label)));
    const err = h('p.error', { role: 'alert' });
    const dlg = h('dialog', { 'aria-label': title });
    const form = h('form', { method: 'dialog' },
      h('h2', {}, title),
      sel && h('label', {}, 'Template', sel),
      h('label', {}, 'New id', idIn, h('span.muted#id-help', {}, 'letters, digits, . _ - (up to 64)')),
      h('label', {}, 'Name', nameIn),
      err,
      h('div.buttons', {},
        h('button', { type: 'button', on: { click: () => { dlg.close(); dlg.remove(); resolve(null); } } }, 'Cancel'),
        h('button.primary', { type: 'submit' }, 'Create')));
    sel?.addEventListener('change', () => {
      const t = templates.find(x => x.key === sel.value);
      idIn.value = uniqueId(t.idBase, taken);
    });
    form.addEventListener('submit', ev => {
      ev.preventDefault();
      const v = idIn.value.trim();
      if (!ID_RE.test(v) || v.includes('..')) { err.textContent = 'The id must be letters, digits, . _ - (no "..").'; return; }
      if (taken.has(v)) { err.textContent = `A patient "${v}" exists already.`; return; }
      dlg.close(); dlg.remove();
      resolve({ id: v, name: nameIn.value.trim(), template: sel ? sel.value : template });
    });
    dlg.addEventListener('cancel', () => { dlg.remove(); resolve(null); });
    dlg.append(form);
    document.body.append(dlg);
    dlg.showModal();
    idIn.select();
  });
}

/** The list page's elements, empty (the markup web/src/first_view.cpp renders into index.html: keep
 * the two identical, the browser test compares them). */
function listMarkup(q) {
  return h('div.patients-page', {},
    h('h1', {}, 'Patients'),
    h('div.list-tools', {},
      h('label', { for: 'patient-search' }, 'Search',
        h('input', { type: 'search', id: 'patient-search', value: q, placeholder: 'id, name or diagnosis', 'aria-controls': 'patient-table' })),
      h('button.primary', { type: 'button' }, 'New patient…'),
      h('span.muted', { 'aria-live': 'polite' })),
    h('table.patients#patient-table', {},
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Patient'), h('th', { scope: 'col' }, 'Diagnosis'), h('th', { scope: 'col' }, h('span.muted', {}, 'Actions')))),
      h('tbody')));
}

/** One row of the list (the same markup as web/src/first_view.cpp). */
function row(p) {
  const href = routeHash('patient', p.id);
  return h('tr', { 'data-id': p.id },
    // elementtiming: the browser test reads when the list was first painted (Element Timing API)
    h('td', { elementtiming: 'patient-list' }, h('a', { href }, p.name || p.id), h('div.muted', {}, p.id)),
    h('td', {}, p.summary || ''),
    h('td.actions', {},
      h('a.button', { href, 'aria-label': `Open ${p.id}` }, 'Open'), ' ',
      h('button', { type: 'button', 'data-action': 'duplicate', 'aria-label': `Duplicate ${p.id}` }, 'Duplicate'), ' ',
      h('button', { type: 'button', 'data-action': 'delete', 'aria-label': `Delete ${p.id}` }, 'Delete')));
}

const countText = n => `${n} patient${n === 1 ? '' : 's'}`;

/**
 * The list page. catalogue: the catalogue or its promise (needed only by the "new patient" dialog).
 * On the first page, the unfiltered list the server rendered into <main> (index.html's first view)
 * is adopted as it is, with no request; otherwise the list is asked for and built.
 */
export async function patientsPage(root, route, catalogue) {
  const q0 = (route.params.q || '').trim();
  const served = root.querySelector(':scope > .patients-page.first-view');   // app.js keeps it only unfiltered
  const page = served || listMarkup(q0);
  const search = page.querySelector('#patient-search');
  const tbody = page.querySelector('tbody');
  const count = page.querySelector('.list-tools .muted');
  let patients = served ? [...tbody.rows].map(r => ({ id: r.dataset.id })) : [];
  const catalogueReady = Promise.resolve(catalogue);
  catalogueReady.catch(() => {});   // a failure is reported when the dialog needs it

  async function create() {
    let cat;
    try { cat = await catalogueReady; } catch (e) { status(`No templates: ${e.message}`, 'error'); return; }
    const templates = [
      ...(cat.examples || []).map(e => ({ key: 'example:' + e.id, label: `Example: ${e.name}`, idBase: `${e.id}-new` })),
      ...(cat.disorders || []).map(d => ({ key: 'disorder:' + d.type, label: `Normal + right ${d.label}`, idBase: `new-${d.type}` })),
    ];
    if (!templates.some(t => t.key === 'example:normal')) templates.unshift({ key: 'blank', label: 'Normal (no disorder)', idBase: 'new-patient' });
    const taken = new Set(patients.map(p => p.id));
    const first = templates.find(t => t.key === 'example:normal') || templates[0];
    const r = await patientDialog({ title: 'New patient from a template', templates, template: first.key, id: uniqueId(first.idBase, taken), taken });
    if (!r) return;
    try {
      let created;
      if (r.template.startsWith('example:')) {
        created = await api.createPatient({ id: r.id }, r.template.slice(8));
        if (r.name) {
          const got = await api.getPatient(r.id);
          const saved = await api.savePatient(r.id, { ...got.data, name: r.name }, got.etag);
          created = saved;
        }
      } else {
        const entry = (cat.disorders || []).find(d => 'disorder:' + d.type === r.template);
        const patient = { schema: 'eyesim.patient/1', id: r.id, name: r.name || (entry ? `Right ${entry.label}` : 'New patient'),
          eyes: { right: entry ? { disorders: [newItem(entry)] } : {}, left: {} } };
        created = await api.createPatient({ id: r.id, patient });
      }
      status(`Created ${r.id}`, 'ok');
      location.hash = routeHash('patient', r.id);
    } catch (e) { status(`Could not create ${r.id}: ${e.message}`, 'error'); }
  }

  async function duplicate(p) {
    const taken = new Set(patients.map(x => x.id));
    const r = await patientDialog({ title: `Duplicate ${p.id}`, template: p.id, id: uniqueId(`${p.id}-copy`, taken), taken });
    if (!r) return;
    try {
      await api.createPatient({ id: r.id }, p.id);
      if (r.name) {
        const got = await api.getPatient(r.id);
        await api.savePatient(r.id, { ...got.data, name: r.name }, got.etag);
      }
      status(`Duplicated ${p.id} as ${r.id}`, 'ok');
      location.hash = routeHash('patient', r.id);
    } catch (e) { status(`Could not duplicate: ${e.message}`, 'error'); }
  }

  async function remove(p) {
    if (!confirm(`Move ${p.id} to the trash?`)) return;
    try { await api.deletePatient(p.id); status(`${p.id} moved to the trash`, 'ok'); load(); }
    catch (e) { status(e.message, 'error'); }
  }

  function fill() {
    tbody.replaceChildren(...patients.map(row));
    count.textContent = countText(patients.length);
  }

  let seq = 0;
  async function load() {
    const mine = ++seq;
    try {
      const list = await api.listPatients(search.value.trim());
      if (mine !== seq) return;
      patients = list;
      fill();
    } catch (e) { status(e.message, 'error'); }
  }
  let timer = null;
  search.addEventListener('input', () => {
    clearTimeout(timer);
    timer = setTimeout(() => { history.replaceState(null, '', routeHash('patients', null, { q: search.value.trim() })); load(); }, 120);
  });

  page.querySelector('.list-tools button.primary').addEventListener('click', create);
  tbody.addEventListener('click', ev => {
    const button = ev.target.closest('button[data-action]');
    const p = button && patients.find(x => x.id === button.closest('tr').dataset.id);
    if (p) (button.dataset.action === 'duplicate' ? duplicate : remove)(p);
  });
  if (served) {
    served.classList.remove('first-view');
    if (search.value.trim()) search.dispatchEvent(new Event('input'));   // typed before this code ran
  } else {
    root.append(page);
    await load();
  }
  return { accepts: () => true, dispose: () => clearTimeout(timer) };
}
