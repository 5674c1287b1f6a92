"""Reference renders of the multiple-scattering scenes with Mitsuba 3 (volpath), run by hand.

    python validation/mitsuba/render.py                 # every scene in scenes/, full multiple scattering
    python validation/mitsuba/render.py --single        # single scattering only (max_depth 2): the calibration
    python validation/mitsuba/render.py blob-tau2-hg --spp 4096

Setup: `pip install mitsuba numpy`; the llvm variant needs libLLVM >= 19 (Debian: apt-get install
libllvm19; DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1). `--variant scalar_rgb` needs
nothing but is slower. Scenes come from `node validation/mitsuba/scenes.js`.

Each scene is rendered as K independent passes (different seeds); their mean is the reference and
their spread gives the standard error of every pixel. Writes refs/<id>[.single].f32 (float32 RGB,
row 0 at the top, x fastest), refs/<id>[.single].stderr.f32 (the standard error of
each value, same layout) and refs/<id>[.single].json: the recipe (scene hash, spp, passes, seeds,
variant, Mitsuba version, max_depth), the seconds taken, the RMS relative standard error, and the
output's sha256. The gates (validation/gates/lesson-07.js) read only these committed files.
"""
import argparse, hashlib, json, os, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))


def load_mitsuba(variant):
    os.environ.setdefault('DRJIT_LIBLLVM_PATH', '/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1')
    import mitsuba as mi
    mi.set_variant(variant)
    return mi


def phase_dict(p):
    if p['kind'] == 'hg':
        return {'type': 'hg', 'g': p['g']}
    if p['kind'] == 'isotropic':
        return {'type': 'isotropic'}
    if p['kind'] == 'dualLobe':
        # blendphase: (1 − weight)·phase1 + weight·phase2
        return {'type': 'blendphase', 'weight': p['w2'], 'phase1': {'type': 'hg', 'g': p['g1']}, 'phase2': {'type': 'hg', 'g': p['g2']}}
    raise ValueError('phase kind %s has no Mitsuba counterpart here' % p['kind'])


def sky_bitmap(mi, np, sky, width=512):
    """Lat-long environment: the upper half the sky's radiance, the lower half the ground's (Mitsuba's +y up)."""
    h = width // 2
    img = np.zeros((h, width, 3), dtype=np.float32)
    img[: h // 2] = sky['radiance']
    img[h // 2:] = sky['groundRadiance']
    return mi.Bitmap(img)


def scene_dict(mi, np, s, spp, seed, max_depth):
    c = s['config']
    cam, d, med = c['camera'], c['medium']['density'], c['medium']
    grid = np.fromfile(os.path.join(HERE, s['gridPath']), dtype=np.float32).reshape(d['dims'][2], d['dims'][1], d['dims'][0], 1)
    bmin, bmax = np.array(d['boundsMin'], float), np.array(d['boundsMax'], float)
    size, centre = bmax - bmin, (bmin + bmax) / 2
    T = mi.ScalarTransform4f
    beta_t = med['betaS'][0] + med['betaA'][0]
    scene = {
        'type': 'scene',
        'integrator': {'type': 'volpath', 'max_depth': max_depth, 'hide_emitters': True},
        'sensor': {
            'type': 'perspective', 'fov': cam['fovXDeg'], 'fov_axis': 'x', 'near_clip': cam['near'], 'far_clip': cam['far'],
            'to_world': T().look_at(origin=cam['position'], target=cam['target'], up=cam['up']),
            'film': {'type': 'hdrfilm', 'width': cam['width'], 'height': cam['height'], 'rfilter': {'type': 'box'}, 'pixel_format': 'rgb', 'component_format': 'float32'},
            'sampler': {'type': 'independent', 'sample_count': spp, 'seed': seed},
        },
        'sun': {'type': 'directional', 'direction': [-v for v in c['sun']['directionToSun']], 'irradiance': {'type': 'rgb', 'value': c['sun']['irradiance']}},
        'cloud': {
            'type': 'cube', 'to_world': T().translate(centre.tolist()) @ T().scale((size / 2).tolist()),
            'bsdf': {'type': 'null'},
            'interior': {
                'type': 'heterogeneous', 'albedo': med['betaS'][0] / beta_t, 'scale': beta_t,
                'sigma_t': {'type': 'gridvolume', 'grid': mi.VolumeGrid(grid), 'filter_type': 'trilinear',
                            'to_world': T().translate(bmin.tolist()) @ T().scale(size.tolist())},
                'phase': phase_dict(med['phase']),
            },
        },
    }
    if any(s['sky']['radiance']) or any(s['sky']['groundRadiance']):
        # Mitsuba's envmap is +y up; the scenes are z up.
        scene['sky'] = {'type': 'envmap', 'bitmap': sky_bitmap(mi, np, s['sky']), 'to_world': T().rotate([1, 0, 0], 90)}
    return scene


def render(mi, np, s, spp, passes, max_depth):
    images = []
    for k in range(passes):
        sc = mi.load_dict(scene_dict(mi, np, s, spp // passes, 1000 + k, max_depth))
        images.append(np.array(mi.render(sc), dtype=np.float64))
    stack = np.stack(images)
    mean = stack.mean(axis=0)
    stderr = stack.std(axis=0, ddof=1) / np.sqrt(passes)
    lum, lum_se = mean.mean(axis=2), stderr.mean(axis=2)
    ref = max(lum.max(), 1e-30)
    mask = lum > 0.05 * ref
    rel_se = float(np.sqrt(np.mean((lum_se[mask] / lum[mask]) ** 2))) if mask.any() else 0.0
    return mean.astype(np.float32), stderr.astype(np.float32), rel_se


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('ids', nargs='*')
    ap.add_argument('--spp', type=int, default=8192)
    ap.add_argument('--passes', type=int, default=8)
    ap.add_argument('--single', action='store_true', help='max_depth 2: single scattering (calibration)')
    ap.add_argument('--variant', default='llvm_ad_rgb')
    a = ap.parse_args()
    import numpy as np
    mi = load_mitsuba(a.variant)
    ids = a.ids or sorted(f[:-5] for f in os.listdir(os.path.join(HERE, 'scenes')) if f.endswith('.json'))
    os.makedirs(os.path.join(HERE, 'refs'), exist_ok=True)
    for i in ids:
        path = os.path.join(HERE, 'scenes', i + '.json')
        text = open(path, 'rb').read()
        s = json.loads(text)
        max_depth = 2 if a.single else -1
        t0 = time.time()
        img, stderr, rel_se = render(mi, np, s, a.spp, a.passes, max_depth)
        secs = time.time() - t0
        tag = i + ('.single' if a.single else '')
        out = os.path.join(HERE, 'refs', tag + '.f32')
        img.tofile(out)
        stderr.tofile(os.path.join(HERE, 'refs', tag + '.stderr.f32'))
        meta = {
            'id': i, 'scattering': 'single' if a.single else 'multiple', 'maxDepth': max_depth,
            'width': img.shape[1], 'height': img.shape[0], 'channels': 3, 'layout': 'float32 RGB, row 0 at the top, x fastest',
            'spp': a.spp, 'passes': a.passes, 'seeds': [1000 + k for k in range(a.passes)], 'sampler': 'independent', 'filter': 'box',
            'integrator': 'volpath', 'variant': a.variant, 'mitsuba': mi.__version__,
            'sceneSha256': hashlib.sha256(text).hexdigest(), 'outputSha256': hashlib.sha256(img.tobytes()).hexdigest(),
            'relStdErr': rel_se, 'stderrFile': tag + '.stderr.f32', 'stderrSha256': hashlib.sha256(stderr.tobytes()).hexdigest(), 'seconds': round(secs, 1),
            'command': 'python validation/mitsuba/render.py %s--spp %d --passes %d %s' % ('--single ' if a.single else '', a.spp, a.passes, i),
        }
        json.dump(meta, open(os.path.join(HERE, 'refs', tag + '.json'), 'w'), indent=1)
        print('%-28s %s  %6.1f s  rel. std. error %.4f' % (tag, img.shape, secs, rel_se), flush=True)


if __name__ == '__main__':
    sys.exit(main())
