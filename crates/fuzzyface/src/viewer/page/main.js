// The viewer page: the rig and muscle list from the server, then the
// controls, the presets and the live connection.
import { $, viewer, S, showError } from "./state.js";
import { api } from "./api.js";
import { gl, loadRig, draw } from "./rig.js";
import { buildDeclared, buildMuscles, buildPresets, connect } from "./controls.js";
import "./explain.js";
import "./timeline.js";

(async () => {
  try {
    if (!gl) throw new Error("this browser has no WebGL 2");
    const [rigBytes, list] = await Promise.all([(await api("/api/rig")).arrayBuffer(), (await api("/api/muscles")).json()]);
    S.muscles = list;
    loadRig(rigBytes);
    buildMuscles(); await buildPresets(); await buildDeclared(); draw();
    viewer.ready = true; connect();
  } catch (e) { showError(String(e)); $("status").textContent = "failed"; }
})();
