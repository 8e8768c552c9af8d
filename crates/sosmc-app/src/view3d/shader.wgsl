// The 3D view's one shader: lines (grid, axes, reference, trajectories) and flat-shaded
// triangles (the quadrotors) share it. Kept within WebGL2 limits: one uniform buffer, no
// storage buffers, no textures.

struct Globals {
    clip_from_world: mat4x4<f32>,
    // x, y: playback sample index of trajectory A and B; z: trail length in samples;
    // w: how far (0..1) a trajectory outside its trail fades towards the background.
    playback: vec4<f32>,
    // The clear colour the faded part of a trajectory blends towards (sRGB).
    background: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) pos: vec3<f32>,
    @location(1) color: vec4<f32>,
    // x: sample index along a trajectory; y: its channel (0 = A, 1 = B), < 0 = plain.
    @location(2) aux: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) aux: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.pos, 1.0);
    out.color = v.color;
    out.aux = v.aux;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    if in.aux.y < -0.5 {
        return in.color;
    }
    // The trail is the stretch (now − trail, now] of the path; the interpolated sample index
    // makes it end exactly at the playback time, between two samples if need be.
    let now = select(globals.playback.x, globals.playback.y, in.aux.y > 0.5);
    let behind = now - in.aux.x;
    let in_trail = behind >= 0.0 && behind <= globals.playback.z;
    let fade = select(globals.playback.w, 0.0, in_trail);
    return vec4<f32>(mix(in.color.rgb, globals.background.rgb, fade), 1.0);
}
