# yaml-language-server: $schema=../../../schemas/scene.schema.json
# Golden-file scene for tests/render/test_svg_golden.py: one curve per path kind
# (open and closed cubic Béziers, a quadratic B-spline, a degree-4 Bézier that is
# flattened, open and closed polylines), with fills, alpha and a hidden stroke.
# Changing this file means regenerating frame_0005.svg (INBETWEEN_UPDATE_GOLDEN=1).
inbetween: 1
canvas: {width: 120, height: 90, background: "#fafafa"}
timing: {fps: 24, frames: [0, 10]}
interpolation: {method: tcb, ends: natural}
curves:
  arc:
    basis: bezier
    style: {stroke: "#222222", width: 1.5}
    keys:
      - {t: 0, cvs: [[10, 80], [20, 40], [40, 40], [50, 80]]}
      - {t: 4, cvs: [[12, 78], [24, 30], [44, 36], [52, 76]], tension: 0.3, bias: -0.2}
      - {t: 10, cvs: [[10, 70], [30, 20], [50, 20], [60.25, 70]]}
  blob:
    basis: bezier
    closed: true
    style: {stroke: "rgba(0, 0, 160, 0.5)", width: 1, fill: "#f4d3b080"}
    keys:
      - {t: 0, cvs: [[80, 20], [95, 20], [100, 30], [100, 40], [100, 55], [85, 60], [75, 50], [65, 40], [65, 20]]}
      - {t: 10, cvs: [[82, 22], [97, 18], [104, 30], [102, 42], [100, 57], [83, 62], [73, 52], [63, 42], [67, 22]]}
  wave:
    basis: bspline
    degree: 2
    knots: uniform
    interpolation: {method: linear}
    style: {stroke: teal, width: 0.75}
    keys:
      - {t: 0, cvs: [[5, 5], [15, 15], [25, 5], [35, 15], [45, 5]]}
      - {t: 10, cvs: [[5, 10], [15, 20], [25, 10], [35, 20], [45, 10]]}
  quartic:
    degree: 4
    interpolation: {method: catmull-rom}
    style: {stroke: "#a00", width: 1}
    keys:
      - {t: 0, cvs: [[60, 85], [70, 75], [80, 85], [90, 75], [100, 85]]}
      - {t: 10, cvs: [[60, 80], [70, 70], [80, 80], [90, 70], [110, 80]]}
  zigzag:
    basis: polyline
    interpolation: {method: step}
    keys:
      - {t: 0, cvs: [[5, 60], [10, 50], [15, 60], [20, 50]]}
      - {t: 5, cvs: [[5, 62], [10, 52], [15, 62], [20, 52]]}
  tri:
    basis: polyline
    closed: true
    style: {stroke: none, fill: "#3c6"}
    keys:
      - {t: 0, cvs: [[30, 85], [40, 65], [-0.0001, 85]]}
