// The parts of three.js the report viewer uses; scripts/refresh-three.sh
// bundles them (tree-shaken, minified) into vendor/three-bundle.min.js,
// which exposes them as the global THREE.
export {
  AmbientLight, Box3, BufferAttribute, BufferGeometry, Color, DirectionalLight, Group, LineBasicMaterial,
  LineSegments, Mesh, MeshLambertMaterial, PerspectiveCamera, Points, PointsMaterial, Raycaster, Scene, Sphere,
  SphereGeometry, MeshBasicMaterial, MathUtils, FrontSide, Vector2, Vector3, WebGLRenderer, DoubleSide,
} from 'three';
export { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
