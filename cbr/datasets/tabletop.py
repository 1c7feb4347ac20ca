"""Procedural tabletop demonstrations: the bundled case library and its generator.

``vcbr generate tabletop OUT`` renders overhead 300 x 180 initial/final image pairs of four skills
(box-closing, pouring, block-stacking, block-sorting) by 9 participants, each with a style of
their own (table texture, lighting, camera offset and tilt, placement habits), 3 object kinds per
skill (two standard, one novel for the analogical protocol) x 3 orientations. Realism where the
retrieval methods care: textured objects and table, printed labels (SIFT features), soft shadows,
shading, sensor noise, JPEG compression, a small camera jitter between S_i and S_f, and, in a
share of the states, the demonstrator's hand and arm left in view. Scenes are drawn at twice the
size and reduced with area averaging, so edges are anti-aliased. The same seed gives the same
manifest and the same image bytes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from cbr.errors import InputError
from cbr.library import write_manifest, write_trajectory


W, H = 300, 180
SS = 2                      # supersampling factor
CW, CH = W * SS, H * SS
SKILLS = ("box-closing", "pouring", "block-stacking", "block-sorting")
KINDS = ("a", "b", "novel")
ORIENTATIONS = (0.0, 35.0, -35.0)   # axis of the layout, degrees
OBJECT_NAMES = {"box-closing": "box", "pouring": "pour", "block-stacking": "blocks",
                "block-sorting": "blocks"}


# -- textures and sprites ------------------------------------------------------------------------
def value_noise(rng: np.random.Generator, h: int, w: int, cell: int) -> np.ndarray:
    """Smooth noise in [0, 1], features about ``cell`` px across."""
    small = rng.random((max(2, h // cell + 2), max(2, w // cell + 2))).astype(np.float32)
    return cv2.resize(small, (w, h), interpolation=cv2.INTER_CUBIC).clip(0, 1)


def table_texture(rng: np.random.Generator, style: dict) -> np.ndarray:
    base = np.array(style["table"], np.float32)
    if style["grain"]:  # wood: stretched noise bent into stripes
        n = value_noise(rng, CH, CW, 40)
        yy = np.arange(CH, dtype=np.float32)[:, None]
        stripes = np.sin(yy / style["grain_scale"] + 3.0 * n) * 0.5 + 0.5
        tex = 0.86 + 0.12 * stripes + 0.06 * (value_noise(rng, CH, CW, 3) - 0.5)
    else:  # laminate / cloth: speckle over smooth blotches
        tex = 0.85 + 0.2 * value_noise(rng, CH, CW, 60) + 0.12 * (value_noise(rng, CH, CW, 2) - 0.5)
    return base[None, None, :] * tex[:, :, None]


def put_text(sprite: np.ndarray, text: str, org: tuple, scale: float, ink: tuple, thick: int) -> None:
    """putText onto a float sprite (OpenCV draws text on 8-bit images only): via an AA mask."""
    mask = np.zeros(sprite.shape[:2], np.uint8)
    cv2.putText(mask, text, org, cv2.FONT_HERSHEY_DUPLEX, scale, 255, thick, cv2.LINE_AA)
    a = (mask.astype(np.float32) / 255.0)[:, :, None]
    sprite[:] = sprite * (1 - a) + np.array(ink, np.float32)[None, None, :] * a


def printed_label(rng: np.random.Generator, sprite: np.ndarray, ink: tuple, scale: float) -> None:
    """Print a random logo (text, circle, bars) onto a sprite: the features SIFT latches onto."""
    h, w = sprite.shape[:2]
    letters = "ABCDEFGHKMNPRSTXZ"
    text = "".join(rng.choice(list(letters), size=int(rng.integers(2, 4))))
    fs = scale * min(w, h) / 60.0
    (tw, th), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_DUPLEX, fs, 1)
    org = (int((w - tw) / 2), int((h + th) / 2))
    put_text(sprite, text, org, fs, ink, max(1, int(2 * fs)))
    r = int(min(w, h) * 0.12)
    cv2.circle(sprite, (int(w * 0.2), int(h * 0.25)), r, ink, 2, cv2.LINE_AA)
    for i in range(3):
        x = int(w * (0.62 + 0.08 * i))
        cv2.line(sprite, (x, int(h * 0.78)), (x, int(h * 0.9)), ink, 2, cv2.LINE_AA)


def flat_sprite(rng: np.random.Generator, w: int, h: int, colour: tuple, noise: float = 0.12,
                cell: int = 6) -> np.ndarray:
    tex = 1.0 + noise * (value_noise(rng, h, w, cell) - 0.5) + 0.05 * (value_noise(rng, h, w, 1) - 0.5)
    sprite = np.array(colour, np.float32)[None, None, :] * tex[:, :, None]
    # bevel: lighter top-left edge, darker bottom-right edge
    e = max(2, min(w, h) // 14)
    sprite[:e, :] *= 1.12
    sprite[:, :e] *= 1.08
    sprite[-e:, :] *= 0.8
    sprite[:, -e:] *= 0.85
    return sprite


def beans(rng: np.random.Generator, sprite: np.ndarray, mask: np.ndarray, kind: str,
          density: float = 1.0) -> None:
    """Fill the masked area of a sprite with beans: coffee (brown) or white with black flecks."""
    h, w = sprite.shape[:2]
    n = int(density * mask.sum() / 40)
    ys, xs = np.nonzero(mask)
    if len(xs) == 0 or n == 0:
        return
    pick = rng.integers(0, len(xs), n)
    for x, y in zip(xs[pick], ys[pick]):
        ang = float(rng.uniform(0, 180))
        if kind == "white":
            base = np.array([205, 220, 228], np.float32) * rng.uniform(0.85, 1.05)
        else:
            base = np.array([30, 52, 85], np.float32) * rng.uniform(0.7, 1.3)
        ax = (int(rng.integers(6, 8)), int(rng.integers(4, 6)))
        cv2.ellipse(sprite, (int(x), int(y)), ax, ang, 0, 360, base.tolist(), -1, cv2.LINE_AA)
        if kind == "white":
            if rng.random() < 0.5:
                cv2.circle(sprite, (int(x + rng.integers(-2, 3)), int(y + rng.integers(-2, 3))), 1,
                           (20, 20, 20), -1, cv2.LINE_AA)
        else:
            dx, dy = math.cos(math.radians(ang)) * ax[0] * 0.7, math.sin(math.radians(ang)) * ax[0] * 0.7
            cv2.line(sprite, (int(x - dx), int(y - dy)), (int(x + dx), int(y + dy)),
                     (base * 0.45).tolist(), 1, cv2.LINE_AA)
            cv2.circle(sprite, (int(x - 2), int(y - 2)), 1, (base * 1.8).clip(0, 255).tolist(), -1)


def vessel(rng: np.random.Generator, d: int, rim: tuple, inner: tuple, fill: str | None,
           square: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """A round (or square) container seen from above; ``fill`` is a bean kind or None."""
    sprite = np.zeros((d, d, 3), np.float32)
    mask = np.zeros((d, d), np.uint8)
    c, r = d // 2, d // 2 - 1
    if square:
        cv2.rectangle(mask, (1, 1), (d - 2, d - 2), 255, -1)
    else:
        cv2.circle(mask, (c, c), r, 255, -1, cv2.LINE_AA)
    sprite[:] = np.array(rim, np.float32)
    t = max(3, d // 10)
    inside = np.zeros_like(mask)
    if square:
        cv2.rectangle(inside, (t, t), (d - 1 - t, d - 1 - t), 255, -1)
    else:
        cv2.circle(inside, (c, c), r - t, 255, -1, cv2.LINE_AA)
    yy, xx = np.mgrid[0:d, 0:d].astype(np.float32)
    shade = 0.75 + 0.35 * ((xx + yy) / (2 * d))  # inner wall shadow
    inner_img = np.array(inner, np.float32)[None, None, :] * shade[:, :, None]
    sel = inside > 0
    sprite[sel] = inner_img[sel]
    if fill:
        beans(rng, sprite, inside > 0, fill)
    # rim highlight
    if not square:
        cv2.circle(sprite, (c, c), r - 1, (np.array(rim) * 1.15).clip(0, 255).tolist(), 2, cv2.LINE_AA)
    return sprite, mask


def box_sprites(rng: np.random.Generator, kind: str) -> tuple:
    """(open box, box mask, lid, lid mask) for a box kind."""
    spec = {"a": ((96, 128, 170), (70, 48), (40, 40, 40)),     # brown cardboard
            "b": ((160, 96, 40), (58, 58), (240, 240, 240)),   # blue printed box
            "novel": ((60, 60, 175), (92, 40), (235, 235, 235))}[kind]  # red elongated box
    colour, (w, h), ink = spec
    w, h = w * SS, h * SS
    box = flat_sprite(rng, w, h, colour)
    t = max(4, w // 12)
    inner = flat_sprite(rng, w - 2 * t, h - 2 * t, tuple(0.45 * np.array(colour)), noise=0.2)
    yy = np.linspace(0.6, 1.0, h - 2 * t, dtype=np.float32)[:, None, None]
    box[t:h - t, t:w - t] = inner * yy
    lid = flat_sprite(rng, w + 8, h + 8, tuple(np.array(colour) * 1.08))
    printed_label(rng, lid, ink, 1.6)
    return box, np.full((h, w), 255, np.uint8), lid, np.full((h + 8, w + 8), 255, np.uint8)


def block_sprite(rng: np.random.Generator, kind: str, colour_index: int) -> tuple:
    palettes = {"a": [(60, 140, 200), (70, 170, 90)],       # wooden letter blocks: amber/green
                "b": [(40, 40, 200), (200, 120, 30)],       # plastic: red/blue
                "novel": [(180, 80, 170), (60, 200, 210)]}  # foam: purple/yellow
    size = {"a": 30, "b": 26, "novel": 34}[kind] * SS
    colour = palettes[kind][colour_index % 2]
    sprite = flat_sprite(rng, size, size, colour, noise=0.15 if kind != "b" else 0.05)
    ink = (30, 30, 30) if kind != "b" else (240, 240, 240)
    if kind == "novel":
        for _ in range(5):
            cv2.circle(sprite, (int(rng.integers(8, size - 8)), int(rng.integers(8, size - 8))),
                       4, ink, -1, cv2.LINE_AA)
    else:
        letter = str(rng.choice(list("ABCDEFGHKLMNPRS")))
        fs = size / 34.0
        (tw, th), _ = cv2.getTextSize(letter, cv2.FONT_HERSHEY_DUPLEX, fs, 2)
        put_text(sprite, letter, ((size - tw) // 2, (size + th) // 2), fs, ink, 2)
    return sprite, np.full((size, size), 255, np.uint8)


def pour_sprites(rng: np.random.Generator, kind: str, full_source: bool) -> tuple:
    """(source vessel, mask, destination vessel, mask) before or after pouring."""
    spec = {"a": (58, (225, 225, 225), (200, 200, 205), 76, (170, 110, 50), (190, 150, 110), "coffee", False),
            "b": (54, (40, 40, 170), (60, 60, 150), 72, (235, 235, 235), (215, 215, 215), "coffee", False),
            "novel": (50, (200, 200, 120), (170, 175, 110), 80, (50, 90, 60), (60, 100, 70), "white", True)}
    d_src, rim_s, in_s, d_dst, rim_d, in_d, material, square = spec[kind]
    src = vessel(rng, d_src * SS, rim_s, in_s, material if full_source else None, square=square)
    dst = vessel(rng, d_dst * SS, rim_d, in_d, None if full_source else material)
    return src + dst


# -- compositing ---------------------------------------------------------------------------------
@dataclass
class Placed:
    sprite: np.ndarray
    mask: np.ndarray
    x: float        # centre, canvas px
    y: float
    angle: float    # degrees
    height: float   # shadow length factor


def _warp(img: np.ndarray, item: Placed, flags: int) -> np.ndarray:
    h, w = img.shape[:2]
    m = cv2.getRotationMatrix2D((w / 2.0, h / 2.0), item.angle, 1.0)
    m[0, 2] += item.x - w / 2.0
    m[1, 2] += item.y - h / 2.0
    return cv2.warpAffine(img, m, (CW, CH), flags=flags, borderMode=cv2.BORDER_CONSTANT)


def compose(canvas: np.ndarray, items: list[Placed], light: tuple[float, float]) -> np.ndarray:
    """Soft shadows first (all objects), then the objects in order."""
    shadow = np.zeros((CH, CW), np.float32)
    for it in items:
        m = _warp(it.mask, it, cv2.INTER_LINEAR).astype(np.float32) / 255.0
        off = np.float32([[1, 0, light[0] * it.height], [0, 1, light[1] * it.height]])
        shadow = np.maximum(shadow, cv2.warpAffine(m, off, (CW, CH)))
    shadow = cv2.GaussianBlur(shadow, (0, 0), 5)
    canvas = canvas * (1.0 - 0.45 * shadow)[:, :, None]
    for it in items:
        spr = _warp(it.sprite, it, cv2.INTER_LINEAR)
        a = (_warp(it.mask, it, cv2.INTER_LINEAR).astype(np.float32) / 255.0)[:, :, None]
        canvas = canvas * (1 - a) + spr * a
    return canvas


def hand(rng: np.random.Generator, canvas: np.ndarray, skin: tuple) -> np.ndarray:
    """The demonstrator's arm and hand reaching in from the bottom or a side edge."""
    side = int(rng.integers(0, 3))
    tip = np.array([rng.uniform(0.25, 0.75) * CW, rng.uniform(0.3, 0.7) * CH])
    base = {0: np.array([tip[0] + rng.uniform(-80, 80), CH + 40]),
            1: np.array([-40, tip[1] + rng.uniform(-50, 50)]),
            2: np.array([CW + 40, tip[1] + rng.uniform(-50, 50)])}[side]
    direction = (tip - base) / np.linalg.norm(tip - base)
    normal = np.array([-direction[1], direction[0]])
    arm_w = rng.uniform(34, 44)
    mask = np.zeros((CH, CW), np.uint8)
    poly = np.array([base + normal * arm_w, tip + normal * arm_w * 0.8,
                     tip - normal * arm_w * 0.8, base - normal * arm_w], np.int32)
    cv2.fillPoly(mask, [poly], 255, cv2.LINE_AA)
    palm = tip + direction * 28
    cv2.ellipse(mask, tuple(int(v) for v in palm), (40, 32),
                math.degrees(math.atan2(direction[1], direction[0])), 0, 360, 255, -1, cv2.LINE_AA)
    for i in range(4):
        f0 = palm + direction * 28 + normal * (i - 1.5) * 15
        f1 = f0 + direction * rng.uniform(28, 40)
        cv2.line(mask, tuple(int(v) for v in f0), tuple(int(v) for v in f1), 255, 12, cv2.LINE_AA)
    a = cv2.GaussianBlur(mask.astype(np.float32) / 255.0, (0, 0), 1.2)[:, :, None]
    shade = 0.85 + 0.25 * value_noise(rng, CH, CW, 50)
    skin_img = np.array(skin, np.float32)[None, None, :] * shade[:, :, None]
    sh = cv2.GaussianBlur(np.roll(np.roll(mask, 14, 0), 10, 1).astype(np.float32) / 255, (0, 0), 8)
    canvas = canvas * (1 - 0.35 * sh)[:, :, None]
    return canvas * (1 - a) + skin_img * a


def participant_style(rng: np.random.Generator, index: int) -> dict:
    tables = [(120, 160, 200), (90, 120, 160), (180, 180, 175), (150, 170, 185), (70, 95, 130),
              (200, 205, 210), (110, 130, 140), (140, 150, 120), (160, 140, 150)]
    skins = [(140, 170, 220), (100, 130, 190), (80, 110, 160), (150, 180, 225), (60, 85, 130)]
    ang = rng.uniform(0, 2 * math.pi)
    return {"table": tables[index % len(tables)],
            "grain": bool(index % 2 == 0), "grain_scale": float(rng.uniform(5, 12)),
            "gain": float(rng.uniform(0.8, 1.12)),
            "tint": rng.uniform(0.92, 1.08, 3).astype(np.float32),
            "gradient": (float(rng.uniform(-0.18, 0.18)), float(rng.uniform(-0.18, 0.18))),
            "light": (float(12 * math.cos(ang)), float(12 * math.sin(ang))),
            "camera": (float(rng.uniform(-8, 8)) * SS, float(rng.uniform(-6, 6)) * SS,
                       float(rng.uniform(-3, 3))),
            "tilt": rng.uniform(-6, 6, (4, 2)).astype(np.float32) * SS,
            "centre": (float(rng.uniform(-25, 25)) * SS, float(rng.uniform(-12, 12)) * SS),
            "spread": float(rng.uniform(0.85, 1.15)),
            "skin": skins[index % len(skins)],
            "noise": float(rng.uniform(1.2, 2.4))}


def finish(canvas: np.ndarray, style: dict, rng: np.random.Generator, jitter: float) -> np.ndarray:
    """Lighting, camera pose (offset, roll, tilt, jitter), reduction, sensor noise.

    ``jitter``: the camera moves by up to this many pixels (and jitter * 0.3 degrees of roll)."""
    yy, xx = np.mgrid[0:CH, 0:CW].astype(np.float32)
    gx, gy = style["gradient"]
    light = style["gain"] * (1 + gx * (xx / CW - 0.5) * 2 + gy * (yy / CH - 0.5) * 2)
    r2 = ((xx / CW - 0.5) ** 2 + (yy / CH - 0.5) ** 2)
    light = light * (1 - 0.35 * r2)  # vignetting
    canvas = canvas * light[:, :, None] * style["tint"][None, None, :]
    dx, dy, roll = style["camera"]
    if jitter > 0:
        dx += rng.uniform(-jitter, jitter) * SS
        dy += rng.uniform(-jitter, jitter) * SS
        roll += rng.uniform(-0.3, 0.3) * jitter
    src = np.float32([[0, 0], [CW, 0], [CW, CH], [0, CH]])
    dst = src + style["tilt"]
    persp = cv2.getPerspectiveTransform(src, dst)
    rot = np.vstack([cv2.getRotationMatrix2D((CW / 2, CH / 2), roll, 1.0), [0, 0, 1]])
    rot[0, 2] += dx
    rot[1, 2] += dy
    canvas = cv2.warpPerspective(canvas, rot @ persp, (CW, CH), flags=cv2.INTER_LINEAR,
                                 borderMode=cv2.BORDER_REFLECT)
    small = cv2.resize(canvas, (W, H), interpolation=cv2.INTER_AREA)
    small = small + rng.normal(0, style["noise"], small.shape).astype(np.float32)
    return np.clip(small, 0, 255).astype(np.uint8)


# -- skills ------------------------------------------------------------------------------------
def layout(style: dict, rng: np.random.Generator, orientation: float, separation: float):
    """Centre, unit axis vector and the two end points of a layout."""
    cx = CW / 2 + style["centre"][0] + rng.uniform(-10, 10) * SS
    cy = CH / 2 + style["centre"][1] + rng.uniform(-6, 6) * SS
    th = math.radians(orientation + rng.uniform(-6, 6))
    u = np.array([math.cos(th), -math.sin(th)])
    s = separation * style["spread"] * SS
    c = np.array([cx, cy])
    return c, u, c - u * s / 2, c + u * s / 2, math.degrees(th)


def scene_box(rng, style, kind, orientation, complete=True):
    box, bmask, lid, lmask = box_sprites(rng, kind)
    c, u, p_box, p_lid, th = layout(style, rng, orientation, 100)
    a_box = th + rng.uniform(-8, 8)
    a_lid = th + rng.uniform(-20, 20)
    init = [Placed(box, bmask, *p_box, a_box, 0.9), Placed(lid, lmask, *p_lid, a_lid, 0.2)]
    end_pos = p_box if complete else (p_box + p_lid) / 2 + u * 10
    end = [Placed(box, bmask, *p_box, a_box, 0.9),
           Placed(lid, lmask, *(end_pos + rng.uniform(-3, 3, 2)), a_box + rng.uniform(-4, 4), 1.0)]
    return init, end, p_lid, end_pos


def scene_pour(rng, style, kind, orientation):
    src_full, m_s, dst_empty, m_d = pour_sprites(rng, kind, True)
    src_empty, _, dst_full, _ = pour_sprites(rng, kind, False)
    c, u, p_src, p_dst, th = layout(style, rng, orientation, 110)
    init = [Placed(src_full, m_s, *p_src, th, 1.0), Placed(dst_empty, m_d, *p_dst, th, 0.6)]
    moved = p_src + u * rng.uniform(8, 16) * SS
    end = [Placed(dst_full, m_d, *p_dst, th, 0.6), Placed(src_empty, m_s, *moved, th + rng.uniform(-15, 15), 1.0)]
    for _ in range(int(rng.integers(2, 6))):  # a few spilled beans
        sb = np.zeros((16, 16, 3), np.float32)
        sm = np.zeros((16, 16), np.uint8)
        beans(rng, sb, np.ones((16, 16), bool), "white" if kind == "novel" else "coffee", density=0.2)
        cv2.ellipse(sm, (8, 8), (7, 5), 0, 0, 360, 255, -1)
        pos = p_dst + rng.normal(0, 30, 2) * SS
        end.append(Placed(sb, sm, *pos, rng.uniform(0, 180), 0.05))
    return init, end, p_src, p_dst


def scene_blocks(rng, style, kind, orientation, stacking: bool):
    n = 3 if stacking else 6
    sprites = [block_sprite(rng, kind, i) for i in range(n)]
    c, u, p0, p1, th = layout(style, rng, orientation, 130)
    v = np.array([-u[1], u[0]])
    init = []
    order = rng.permutation(n)
    row = 110 if stacking else 190
    for slot, i in enumerate(order):  # a mixed row along the axis
        t = slot / (n - 1) - 0.5
        pos = c + u * t * row * SS * style["spread"] + v * rng.uniform(-12, 12) * SS
        init.append(Placed(*sprites[i], *pos, th + rng.uniform(-25, 25), 0.5))
    end = []
    if stacking:
        base = init[int(rng.integers(0, n))]
        for level, i in enumerate(order):
            spr, m = sprites[i]
            scale = 1.0 + 0.06 * level
            spr = cv2.resize(spr, None, fx=scale, fy=scale)
            m = cv2.resize(m, None, fx=scale, fy=scale)
            jit = rng.uniform(-3, 3, 2) * SS
            end.append(Placed(spr, m, base.x + jit[0], base.y + jit[1], base.angle + rng.uniform(-10, 10), 0.5 + 0.6 * level))
        dest, src = np.array([base.x, base.y]), np.array([init[0].x, init[0].y])
    else:
        groups = {0: c - u * 45 * SS, 1: c + u * 45 * SS}
        counts = {0: 0, 1: 0}
        for i in range(n):
            g = i % 2
            k = counts[g]
            counts[g] += 1
            pos = groups[g] + v * (k - 1) * 34 * SS + rng.uniform(-3, 3, 2) * SS
            end.append(Placed(*sprites[i], *pos, th + rng.uniform(-6, 6), 0.5))
        src, dest = np.array([init[0].x, init[0].y]), groups[0]
    return init, end, src, dest


def trajectory(rng: np.random.Generator, grasp: np.ndarray, place: np.ndarray, n: int = 40) -> np.ndarray:
    """Synthetic action model: approach, grasp, lift, carry, place, release; x, y in image px."""
    home = np.array([W / 2 + rng.uniform(-40, 40), H + 10.0])
    g, p = grasp / SS, place / SS
    keys = [(home, 0.25, 0), (g, 0.08, 0), (g, 0.02, 1), (g, 0.12, 1), (p, 0.12, 1), (p, 0.03, 0), (home, 0.25, 0)]
    out = []
    per = n // (len(keys) - 1)
    for (a, za, ga), (b, zb, gb) in zip(keys, keys[1:]):
        for s in np.linspace(0, 1, per, endpoint=False):
            e = 0.5 - 0.5 * math.cos(math.pi * s)
            xy = a + (b - a) * e + rng.normal(0, 0.6, 2)
            out.append([xy[0], xy[1], za + (zb - za) * e, gb if s > 0.5 else ga])
    return np.array(out)


def render(rng, style, skill, kind, orientation, clutter_i, clutter_f, complete=True, jitter=1.0):
    tex = table_texture(rng, style)
    if skill == "box-closing":
        init, end, grasp, place = scene_box(rng, style, kind, orientation, complete)
    elif skill == "pouring":
        init, end, grasp, place = scene_pour(rng, style, kind, orientation)
    else:
        init, end, grasp, place = scene_blocks(rng, style, kind, orientation, skill == "block-stacking")
    images = []
    for items, clutter, shake in ((init, clutter_i, 0.0), (end, clutter_f, jitter)):
        canvas = compose(tex.copy(), items, style["light"])
        if clutter:
            canvas = hand(rng, canvas, style["skin"])
        images.append(finish(canvas, style, rng, shake))
    return images[0], images[1], trajectory(rng, grasp, place)


def generate_library(out: str | Path, seed: int = 2015, participants: int = 9,
                     orientations: int = 3, skills: list[str] | None = None, clutter: float = 0.15,
                     quality: int = 75, incomplete: bool = True, jitter: float = 1.0,
                     show_progress: bool = True) -> Path:
    """Render a library folder with its cases.yaml; returns the folder.

    One box-closing demonstration (the last participant's first novel-box one) is left
    incomplete (the lid stops half-way) and marked ``complete: false``, as the paper's
    recordings had one incomplete box-closing demonstration.
    """
    skills = list(skills or SKILLS)
    bad = [s for s in skills if s not in SKILLS]
    if bad:
        raise InputError(f"unknown skill {bad[0]!r}; valid: {', '.join(SKILLS)}")
    if not 1 <= participants <= 999 or not 1 <= orientations <= len(ORIENTATIONS):
        raise InputError(f"participants must be 1..999 and orientations 1..{len(ORIENTATIONS)}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed must be an integer >= 0, not {seed!r}")
    if not 0.0 <= clutter <= 1.0:
        raise InputError("clutter is a share of states: 0..1")
    if not 0.0 <= jitter <= 10.0:
        raise InputError("jitter is in pixels: 0..10")
    if not 10 <= quality <= 100:
        raise InputError("JPEG quality must be 10..100")
    root = Path(out)
    if (root / "cases.yaml").exists():
        raise InputError(f"{root} already holds a case library; choose an empty folder")
    jobs = [(p, s, k, o) for p in range(participants) for s in skills for k in KINDS
            for o in range(orientations)]
    entries = []
    styles = {p: participant_style(np.random.default_rng([seed, p, 0]), p) for p in range(participants)}
    for p, skill, kind, o in tqdm(jobs, desc="render", unit="demo", disable=not show_progress):
        rng = np.random.default_rng([seed, p, SKILLS.index(skill) + 1, KINDS.index(kind) + 1, o + 1])
        group = f"p{p + 1}"
        complete = not (incomplete and skill == "box-closing" and kind == "novel" and o == 0
                        and p == participants - 1)
        clutter_i, clutter_f = bool(rng.random() < clutter), bool(rng.random() < clutter)
        si, sf, traj = render(rng, styles[p], skill, kind, ORIENTATIONS[o], clutter_i, clutter_f,
                              complete, jitter)
        short = OBJECT_NAMES[skill]
        cid = f"{skill}/{group}/{kind}-{o + 1}"
        folder = root / skill / group
        folder.mkdir(parents=True, exist_ok=True)
        stem = f"{kind}-{o + 1}"
        params = [int(cv2.IMWRITE_JPEG_QUALITY), quality]
        for name, img in (("initial", si), ("final", sf)):
            ok, buf = cv2.imencode(".jpg", img, params)
            if not ok:
                raise InputError(f"cannot encode {cid} {name}")
            (folder / f"{stem}-{name}.jpg").write_bytes(buf.tobytes())
        write_trajectory(folder / f"{stem}-trajectory.csv", traj)
        entries.append({"id": cid, "label": skill,
                        "initial": f"{skill}/{group}/{stem}-initial.jpg",
                        "final": f"{skill}/{group}/{stem}-final.jpg",
                        "trajectory": f"{skill}/{group}/{stem}-trajectory.csv",
                        "group": group, "objects": [f"{short}-{kind}"],
                        "object_set": kind, "orientation": o + 1, "complete": complete,
                        "hand_initial": clutter_i, "hand_final": clutter_f})
    write_manifest(root, "tabletop", entries)
    return root


def contact_sheet(library_dir: str | Path, group: str = "p1", orientation: int = 1) -> np.ndarray:
    """One row per skill and object set: initial | final of one participant's demonstration."""
    from cbr.datasets.sheet import contact_sheet as assemble, first_of_each
    from cbr.library import load_library

    _, cases = load_library(library_dir, check_images=False)
    rows = [(c, [c.label, f"objects: {c.metadata['object_set']}", c.group or ""])
            for c in first_of_each(cases, SKILLS, KINDS, "object_set", group, orientation=orientation)]
    if not rows:
        raise InputError(f"no demonstration of {group} at orientation {orientation} in {library_dir}")
    return assemble(rows, label_width=120)
