struct SortingNetworkOutput {
    o0: f32,
    o1: f32,
    o2: f32,
    o3: f32,
    o4: f32,
    o5: f32,
    o6: f32,
    o7: f32,
}

fn sorting_network(p: vec3<f32>) -> SortingNetworkOutput {
    let _v3 = (p.x * p.y);
    let _v4 = (p.y - p.z);
    let _v5 = (p.x * p.z);
    let _v6 = (-p.x);
    let _v8 = (p.y * 0.25f);
    let _v9 = min(p.x, p.y);
    let _v10 = min(p.z, _v3);
    let _v11 = min(_v4, _v5);
    let _v12 = min(_v6, _v8);
    let _v13 = max(p.x, p.y);
    let _v14 = max(p.z, _v3);
    let _v15 = max(_v4, _v5);
    let _v16 = max(_v6, _v8);
    let _v17 = min(_v9, _v13);
    let _v18 = max(_v9, _v13);
    let _v19 = min(_v10, _v14);
    let _v20 = max(_v10, _v14);
    let _v21 = min(_v11, _v15);
    let _v22 = max(_v11, _v15);
    let _v23 = min(_v12, _v16);
    let _v24 = max(_v12, _v16);
    let _v25 = min(_v17, _v19);
    let _v26 = max(_v17, _v19);
    let _v27 = min(_v18, _v20);
    let _v28 = max(_v18, _v20);
    let _v29 = min(_v21, _v23);
    let _v30 = max(_v21, _v23);
    let _v31 = min(_v22, _v24);
    let _v32 = max(_v22, _v24);
    let _v33 = min(_v27, _v26);
    let _v34 = max(_v27, _v26);
    let _v35 = min(_v31, _v30);
    let _v36 = max(_v31, _v30);
    let _v37 = min(_v25, _v29);
    let _v38 = max(_v25, _v29);
    let _v39 = min(_v33, _v35);
    let _v40 = max(_v33, _v35);
    let _v41 = min(_v34, _v36);
    let _v42 = max(_v34, _v36);
    let _v43 = min(_v28, _v32);
    let _v44 = max(_v28, _v32);
    let _v45 = min(_v41, _v38);
    let _v46 = max(_v41, _v38);
    let _v47 = min(_v43, _v40);
    let _v48 = max(_v43, _v40);
    let _v49 = min(_v39, _v45);
    let _v50 = max(_v39, _v45);
    let _v51 = min(_v47, _v46);
    let _v52 = max(_v47, _v46);
    let _v53 = min(_v48, _v42);
    let _v54 = max(_v48, _v42);
    return SortingNetworkOutput(_v37, _v49, _v50, _v51, _v52, _v53, _v54, _v44);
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
    let r = sorting_network(pos.xyz);
    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * 8u;
    out_data[first + 0u] = bitcast<u32>(r.o0);
    out_data[first + 1u] = bitcast<u32>(r.o1);
    out_data[first + 2u] = bitcast<u32>(r.o2);
    out_data[first + 3u] = bitcast<u32>(r.o3);
    out_data[first + 4u] = bitcast<u32>(r.o4);
    out_data[first + 5u] = bitcast<u32>(r.o5);
    out_data[first + 6u] = bitcast<u32>(r.o6);
    out_data[first + 7u] = bitcast<u32>(r.o7);
}
