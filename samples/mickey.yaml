# yaml-language-server: $schema=../schemas/scene.schema.json
# Mickey's head and nose (Hardock 1989, Fig. 1.2): the nose is attached and tangent to
# the head at the fixed head parameter 1.5 in every key, and each key is a rotation of
# the first about the head's centre. Both curves share key times and TCB parameters.
inbetween: 1
canvas: {width: 640, height: 480, background: "#ffffff"}
timing:
  fps: 24
  frames: [0, 48]
  on: 1
interpolation:
  method: tcb
  ends: natural
curves:
  head:
    basis: bezier
    degree: 3
    closed: true
    style: {stroke: "#222222", width: 3, fill: "#f4d3b0"}
    keys:
      - {t: 0, cvs: [[222.218, 172.218], [265.176, 129.261], [334.824, 129.261], [377.782, 172.218], [420.739, 215.176], [420.739, 284.824], [377.782, 327.782], [334.824, 370.739], [265.176, 370.739], [222.218, 327.782], [179.261, 284.824], [179.261, 215.176]]}
      - {t: 24, cvs: [[280.899, 141.671], [340.727, 131.122], [397.779, 171.070], [408.329, 230.899], [418.878, 290.727], [378.930, 347.779], [319.101, 358.329], [259.273, 368.878], [202.221, 328.930], [191.671, 269.101], [181.122, 209.273], [221.070, 152.221]], tension: 0.2, continuity: 0, bias: -0.1}
      - {t: 48, cvs: [[196.634, 212.378], [217.412, 155.290], [280.535, 125.856], [337.622, 146.634], [394.710, 167.412], [424.144, 230.535], [403.366, 287.622], [382.588, 344.710], [319.465, 374.144], [262.378, 353.366], [205.290, 332.588], [175.856, 269.465]]}
  nose:
    basis: bezier
    style: {stroke: "#222222", width: 3}
    interpolation: {method: tcb}
    keys:
      - {t: 0, cvs: [[410.000, 250.000], [410.000, 295.000], [480.000, 305.000], [505.000, 245.000]]}
      - {t: 24, cvs: [[390.107, 313.093], [364.296, 349.955], [415.901, 398.297], [470.794, 363.487]], tension: 0.2, continuity: 0, bias: -0.1}
      - {t: 48, cvs: [[399.694, 203.512], [418.712, 244.296], [486.379, 223.776], [483.680, 158.832]]}
constraints: []
