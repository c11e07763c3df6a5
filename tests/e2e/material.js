// fuzzyface's lighting (the renderer's and the viewer's: the camera and
// lights of `/api/mesh`) as a three.js material on three.js's own morphing
// and skinning chunks, for the e2e pages that compare three.js's frames
// with fuzzyface's renders (tests/e2e/three.mjs, three-vrm.mjs). Colours
// in fuzzyface's files are linear already.

import * as THREE from "three";

export function fuzzyfaceMaterial(view) {
  const L = view.lighting, unit = (v) => new THREE.Vector3(...v).normalize();
  return new THREE.ShaderMaterial({
    vertexColors: true,
    uniforms: {
      key: { value: unit(L.key.direction) }, keyColor: { value: new THREE.Vector3(...L.key.color) },
      fill: { value: unit(L.fill.direction) }, fillColor: { value: new THREE.Vector3(...L.fill.color) },
      ambient: { value: new THREE.Vector3(...L.ambient) }, specular: { value: L.specular }, shininess: { value: L.shininess },
    },
    vertexShader: `
      #include <common>
      #include <color_pars_vertex>
      #include <morphtarget_pars_vertex>
      #include <skinning_pars_vertex>
      varying vec3 vN; varying vec3 vView;
      void main() {
        #include <color_vertex>
        #include <morphinstance_vertex>
        #include <morphcolor_vertex>
        #include <beginnormal_vertex>
        #include <morphnormal_vertex>
        #include <skinbase_vertex>
        #include <skinnormal_vertex>
        #include <begin_vertex>
        #include <morphtarget_vertex>
        #include <skinning_vertex>
        #include <project_vertex>
        vN = normalize(mat3(modelMatrix) * objectNormal);
        vec4 world = modelMatrix * vec4(transformed, 1.0);
        vView = normalize(cameraPosition - world.xyz);
      }`,
    fragmentShader: `
      #include <common>
      #include <color_pars_fragment>
      uniform vec3 key, keyColor, fill, fillColor, ambient;
      uniform float specular, shininess;
      varying vec3 vN; varying vec3 vView;
      void main() {
        vec3 n = normalize(vN), v = normalize(vView); if (dot(n, v) < 0.0) n = -n;
        vec3 albedo = vColor.rgb;
        float dk = dot(n, key), df = dot(n, fill);
        vec3 light = ambient + keyColor * max(dk, 0.0) + fillColor * max(df, 0.0);
        float spec = 0.0;
        if (dk > 0.0) spec += keyColor.x * pow(max(dot(n, normalize(key + v)), 0.0), shininess);
        if (df > 0.0) spec += fillColor.x * pow(max(dot(n, normalize(fill + v)), 0.0), shininess);
        gl_FragColor = vec4(pow(albedo * light + specular * spec, vec3(1.0 / 2.2)), 1.0);
      }`,
    side: THREE.DoubleSide,
  });
}
