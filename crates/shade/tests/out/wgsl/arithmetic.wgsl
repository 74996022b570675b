struct ArithmeticOutput {
    o0: f32,
    o1: f32,
    o2: f32,
    o3: f32,
    o4: f32,
    o5: f32,
    o6: f32,
    o7: f32,
    o8: f32,
}

fn arithmetic(p: vec3<f32>) -> ArithmeticOutput {
    let _v3 = (p.x + p.y);
    let _v4 = (p.x - p.y);
    let _v5 = (p.x * p.y);
    let _v6 = (p.x / p.y);
    let _v7 = (-p.x);
    let _v9 = (p.x * 2.0f);
    let _v11 = (_v9 + 1.0f);
    let _v13 = (p.z / 3.0f);
    let _v15 = (_v13 - 0.5f);
    let _v16 = (_v3 * _v3);
    let _v17 = (_v16 - p.z);
    let _v18 = (p.z + _v5);
    return ArithmeticOutput(_v3, _v4, _v5, _v6, _v7, _v11, _v15, _v17, _v18);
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
    let r = arithmetic(pos.xyz);
    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * 9u;
    out_data[first + 0u] = bitcast<u32>(r.o0);
    out_data[first + 1u] = bitcast<u32>(r.o1);
    out_data[first + 2u] = bitcast<u32>(r.o2);
    out_data[first + 3u] = bitcast<u32>(r.o3);
    out_data[first + 4u] = bitcast<u32>(r.o4);
    out_data[first + 5u] = bitcast<u32>(r.o5);
    out_data[first + 6u] = bitcast<u32>(r.o6);
    out_data[first + 7u] = bitcast<u32>(r.o7);
    out_data[first + 8u] = bitcast<u32>(r.o8);
}
