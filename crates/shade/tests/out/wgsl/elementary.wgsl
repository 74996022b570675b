struct ElementaryOutput {
    o0: f32,
    o1: f32,
    o2: f32,
    o3: f32,
    o4: f32,
    o5: f32,
    o6: f32,
    o7: f32,
    o8: f32,
    o9: f32,
    o10: f32,
    o11: f32,
    o12: f32,
}

fn elementary(p: vec3<f32>) -> ElementaryOutput {
    let _v3 = min(p.x, p.y);
    let _v4 = max(p.x, p.z);
    let _v5 = abs(p.x);
    let _v6 = floor(p.x);
    let _v7 = (p.x - _v6);
    let _v10 = max(p.z, (-1.0f));
    let _v11 = min(_v10, 1.5f);
    let _v12 = abs(p.y);
    let _v13 = sqrt(_v12);
    let _v15 = (_v5 + 0.25f);
    let _v17 = sqrt(_v15);
    let _v18 = (1.0f / _v17);
    let _v19 = (1.0f / p.z);
    let _v21 = (p.x > 0.0f);
    let _v22 = (p.x < 0.0f);
    let _v23 = select(0.0f, (-1.0f), _v22);
    let _v24 = select(_v23, 1.0f, _v21);
    let _v25 = (1.0f - p.z);
    let _v26 = (p.x * _v25);
    let _v27 = (p.y * p.z);
    let _v28 = (_v26 + _v27);
    let _v29 = (p.x < p.y);
    let _v30 = select(1.0f, 0.0f, _v29);
    let _v32 = (p.z - (-1.0f));
    let _v34 = (_v32 / 3.0f);
    let _v35 = max(_v34, 0.0f);
    let _v36 = min(_v35, 1.0f);
    let _v37 = (_v36 * _v36);
    let _v38 = (2.0f * _v36);
    let _v39 = (3.0f - _v38);
    let _v40 = (_v37 * _v39);
    return ElementaryOutput(_v3, _v4, _v5, _v6, _v7, _v11, _v13, _v18, _v19, _v24, _v28, _v30, _v40);
}

struct Params {
    origin: vec4<f32>,
    step_x: vec4<f32>,
    step_y: vec4<f32>,
    step_z: vec4<f32>,
    size: vec4<u32>,
    base: vec4<u32>,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read_write> out_data: array<u32>;

@compute @workgroup_size(64, 1, 1)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (gid.x >= params.size.x || gid.y >= params.size.y || gid.z >= params.size.z) {
        return;
    }
    let g = gid + params.base.xyz;
    let pos = params.origin + f32(g.x) * params.step_x + f32(g.y) * params.step_y + f32(g.z) * params.step_z;
    let r = elementary(pos.xyz);
    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * 13u;
    out_data[first + 0u] = bitcast<u32>(r.o0);
    out_data[first + 1u] = bitcast<u32>(r.o1);
    out_data[first + 2u] = bitcast<u32>(r.o2);
    out_data[first + 3u] = bitcast<u32>(r.o3);
    out_data[first + 4u] = bitcast<u32>(r.o4);
    out_data[first + 5u] = bitcast<u32>(r.o5);
    out_data[first + 6u] = bitcast<u32>(r.o6);
    out_data[first + 7u] = bitcast<u32>(r.o7);
    out_data[first + 8u] = bitcast<u32>(r.o8);
    out_data[first + 9u] = bitcast<u32>(r.o9);
    out_data[first + 10u] = bitcast<u32>(r.o10);
    out_data[first + 11u] = bitcast<u32>(r.o11);
    out_data[first + 12u] = bitcast<u32>(r.o12);
}
