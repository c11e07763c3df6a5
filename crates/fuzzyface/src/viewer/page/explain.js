// The explanations: the rules behind a bar, memberships under a slider.
import { $, EMOTIONS, S, hooks, showError } from "./state.js";
import { postJson } from "./api.js";
import { muscleLabel, felt } from "./controls.js";

let explained = null, hovered = null, explaining = false, explainAgain = false, scrollToExplain = false;
const fmt = (x) => x.toFixed(2);
/** Fetches /api/explain for the current ESV (one request in flight; a
 * change while it runs asks again when it ends). */
const refreshExplain = hooks.refreshExplain = async () => {
  if (!explained && !hovered) return;
  if (S.direct) { showExplanation(null); return; }
  if (explaining) { explainAgain = true; return; }
  explaining = true;
  try {
    const r = await postJson("/api/explain?muscle=" + (explained || "jaw"), JSON.stringify(felt()));
    const x = await r.json();
    if (!r.ok) showError(x.error); else showExplanation(x);
  } finally {
    explaining = false;
    if (explainAgain) { explainAgain = false; refreshExplain(); }
  }
};
/** The aggregated set of one contribution as an SVG plot, with the
 * activated terms' levels and the centroid marked. */
function setPlot(c) {
  // Over the contraction sets' whole range (the outer sets reach past 0 and 1).
  const a = c.aggregated, lo = Math.min(0, a.length ? a[0][0] : 0), hi = Math.max(1, a.length ? a[a.length - 1][0] : 1);
  const W = 300, H = 84, L = 6, B = 14, T = 12, x = (v) => L + (v - lo) / (hi - lo) * (W - 2 * L), y = (v) => H - B - v * (H - B - T);
  const pts = a.map(([p, m]) => `${x(p).toFixed(1)},${y(m).toFixed(1)}`);
  const area = pts.length ? `<polygon points="${x(a[0][0]).toFixed(1)},${y(0)} ${pts.join(" ")} ${x(a[a.length - 1][0]).toFixed(1)},${y(0)}" fill="#c0574b44" stroke="#c0574b" stroke-width="1.2"/>` : "";
  const ticks = [0, 0.5, 1].map((t) => `<text x="${x(t)}" y="${H - 2}" font-size="9" text-anchor="middle" fill="#666">${t}</text>`).join("");
  const cx = x(c.centroid), right = cx > W * 0.6;
  return `<svg viewBox="0 0 ${W} ${H}" role="img" aria-label="aggregated contraction set, centroid ${fmt(c.centroid)}">
    <line x1="${x(lo)}" y1="${y(0)}" x2="${x(hi)}" y2="${y(0)}" stroke="#999"/>${ticks}${area}
    <line class="centroid-marker" x1="${cx}" y1="${y(0)}" x2="${cx}" y2="${T - 4}" stroke="#222" stroke-dasharray="3 2"/>
    <text x="${right ? cx - 3 : cx + 3}" y="${T - 3}" font-size="9.5" text-anchor="${right ? "end" : "start"}">centroid ${c.centroid.toFixed(3)}</text></svg>`;
}
function showExplanation(x) {
  if (hovered) showMemberships(x);
  if (!explained) return;
  const body = $("explain-body"), m = S.muscles.find((q) => q.id === explained);
  $("explain-title").innerHTML = muscleLabel(m);
  if (!x) { body.innerHTML = `<div class="muted">set directly: no rules apply</div>`; return; }
  const me = x.muscles[0];
  $("explain").dataset.value = me.value;
  let html = `<div>mode <b>${x.mode}</b>${x.emotions.length ? " (" + x.emotions.join(" + ") + ")" : ""}: value <b class="value">${me.value.toFixed(3)}</b></div>`;
  // A collection the cross-fade weighs under 0.001 adds nothing visible.
  const faint = me.contributions.filter((c) => c.weight < 1e-3).length;
  for (const c of me.contributions) {
    if (c.weight < 1e-3) continue;
    html += `<div class="contribution" data-centroid="${c.centroid}" data-weight="${c.weight}"><div><b>${c.collection}</b> &times; ${c.weight.toFixed(3)}</div><table>`;
    if (!c.rules.length) html += `<tr><td class="muted">no rule fired: at rest</td></tr>`;
    for (const r of c.rules) {
      const when = r.when.map(([e, t, d]) => `${e} is <b>${t}</b> <span class="muted">${fmt(d)}</span>`).join(" and ");
      html += `<tr class="rule"><td>${r.rule}</td><td>${when} &rarr; <b>${r.then}</b></td><td class="num">${r.activation.toFixed(2)}</td></tr>`;
    }
    html += `</table>${setPlot(c)}</div>`;
  }
  if (faint) html += `<div class="muted">${faint} collection${faint > 1 ? "s" : ""} weighed under 0.001 not shown</div>`;
  body.innerHTML = html;
  // Just opened: bring the whole panel into view.
  if (scrollToExplain) { scrollToExplain = false; $("explain").scrollIntoView({ block: "nearest" }); }
}
function showMemberships(x) {
  for (const el of document.querySelectorAll(".memberships")) el.remove();
  if (!x || !hovered) return;
  const entry = x.memberships.find(([e]) => e === hovered);
  if (!entry) return;
  const row = $("slider-" + hovered).parentElement, d = document.createElement("div");
  d.className = "memberships"; d.id = "memberships";
  d.dataset.emotion = hovered;
  d.innerHTML = entry[1].map(([t, m]) => `<span data-term="${t}" data-degree="${m}">${t} <b>${fmt(m)}</b></span>`).join(" &middot; ");
  row.appendChild(d);
}
for (const e of EMOTIONS) {
  const row = $("slider-" + e).parentElement;
  const enter = () => { hovered = e; refreshExplain(); };
  const leave = () => { if (hovered === e) { hovered = null; showMemberships(null); } };
  row.addEventListener("pointerenter", enter); row.addEventListener("pointerleave", leave);
  row.addEventListener("focusin", enter); row.addEventListener("focusout", leave);
}
$("explain-close").addEventListener("click", () => {
  explained = null; $("explain").hidden = true;
  for (const b of document.querySelectorAll(".bar.selected")) b.classList.remove("selected");
});
const openExplain = hooks.openExplain = (id) => {
  explained = id; $("explain").hidden = false;
  for (const b of document.querySelectorAll(".bar")) b.classList.toggle("selected", b.id === "bar-" + id);
  scrollToExplain = true;
  refreshExplain();
}
