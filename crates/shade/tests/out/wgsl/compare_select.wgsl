struct CompareSelectOutput {
    o0: f32,
    o1: f32,
    o2: f32,
    o3: f32,
    o4: f32,
    o5: f32,
    o6: f32,
}

fn compare_select(p: vec3<f32>) -> CompareSelectOutput {
    let _v3 = (p.x < p.y);
    let _v4 = select(p.y, p.x, _v3);
    let _v5 = (p.x <= p.y);
    let _v8 = select(0.0f, 1.0f, _v5);
    let _v9 = (p.x > p.z);
    let _v10 = select(0.0f, 1.0f, _v9);
    let _v11 = (p.x >= p.z);
    let _v12 = select(0.0f, 1.0f, _v11);
    let _v13 = (p.x == p.y);
    let _v14 = (p.y != p.z);
    let _v15 = (_v13 | _v14);
    let _v16 = select(0.0f, 1.0f, _v15);
    let _v17 = (p.y < p.z);
    let _v18 = (_v3 & _v17);
    let _v19 = (!_v18);
    let _v20 = select(0.0f, 1.0f, _v19);
    let _v21 = (p.x < p.z);
    let _v22 = (p.x > p.y);
    let _v23 = select(_v22, _v17, _v21);
    let _v24 = select(0.0f, 1.0f, _v23);
    return CompareSelectOutput(_v4, _v8, _v10, _v12, _v16, _v20, _v24);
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
    let r = compare_select(pos.xyz);
    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * 7u;
    out_data[first + 0u] = bitcast<u32>(r.o0);
    out_data[first + 1u] = bitcast<u32>(r.o1);
    out_data[first + 2u] = bitcast<u32>(r.o2);
    out_data[first + 3u] = bitcast<u32>(r.o3);
    out_data[first + 4u] = bitcast<u32>(r.o4);
    out_data[first + 5u] = bitcast<u32>(r.o5);
    out_data[first + 6u] = bitcast<u32>(r.o6);
}
