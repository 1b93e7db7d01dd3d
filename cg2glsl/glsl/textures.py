"""Texture lookups: Cg's tex* family -> the target's texture functions, extensions and helpers."""
from __future__ import annotations

from ..tables import intrinsics as itab
from .helpers import glsl_vec
from .printer import PREC, SAMPLER_FEATURES


class TextureWriter:
    def texture(self, e, op, names=None):
        """A lookup as the lowering pass decided it (lower/ops.Lookup); `names`: the sampler and the
        coordinate as the parameters of a helper (Lookup.once)."""
        if op.once and names is None:
            return self.lookup_once(e, op)
        tg = self.target
        kind, form, shadow = op.kind, op.form, op.shadow
        s = self.expr(e.args[0], PREC["="]) if names is None else names[0]
        c = e.args[1] if len(e.args) > 1 else None
        dims = itab.TEXTURE_DIMS[kind]
        if op.via == "1d_as_2d":
            return self.texture_1d_as_2d(e, form, shadow)
        if op.via == "cube_proj":
            return self.texture_cube_proj(e)
        if kind in SAMPLER_FEATURES:
            self.require(SAMPLER_FEATURES[kind], e.span, f"{e.name}()")
        stage_frag = self.prog.stage == "fragment"
        if names is not None:
            coord = cpost = names[1]
        else:
            coord = self.expr(c, PREC["="]) if c is not None else ""
            cpost = self.expr(c, PREC["postfix"]) if c is not None else ""
        if form in ("size", "fetch"):
            self.require("texture_size_fetch", e.span, f"{e.name}()")
        if form == "size":
            lod = self.expr(e.args[1], PREC["="]) if len(e.args) > 1 else "0"
            size = f"textureSize({s})" if kind == "RECT" else f"textureSize({s}, {lod})"
            if kind == "CUBE":
                return f"ivec3({size}, 0)", PREC["primary"]
            pad = {1: f"ivec3({size}, 0, 0)", 2: f"ivec3({size}, 0)", 3: size}[dims if kind != "CUBE" else 2]
            return pad, PREC["primary"]
        if form == "fetch":
            n_c = {1: "x", 2: "xy", 3: "xyz"}[dims]
            if kind == "RECT":
                return f"texelFetch({s}, {cpost}.{n_c})", PREC["primary"]
            lod = f"{cpost}.w" if c.ty.size == 4 else "0"
            return f"texelFetch({s}, {cpost}.{n_c}, {lod})", PREC["primary"]
        if tg.modern_texture:
            if form == "plain":
                text = f"texture({s}, {coord})"
            elif form == "grad":
                dx, dy = (self.expr(x, PREC["="]) for x in e.args[2:4])
                text = f"textureGrad({s}, {coord}, {dx}, {dy})"
            elif form == "proj":
                text = f"textureProj({s}, {coord})"
            elif form in ("lod", "bias"):
                coords, last = self.split_coord(cpost, dims, op.pieces)
                fn = "textureLod" if form == "lod" else "texture"
                text = f"{fn}({s}, {coords}, {last})"
            if shadow:
                text = f"vec4({text})"
            return text, PREC["primary"]
        # GLSL 1.10/1.20: one function name per sampler kind
        base = (itab.LEGACY_SHADOW if shadow else itab.LEGACY_TEXTURE).get(kind)
        if base is None:
            self.unsupported(e.span, f"{e.name}() has no GLSL {tg.name} equivalent")
        if form == "plain":
            text = f"{base}({s}, {coord})"
        elif form == "grad":
            self.require_extension("texture_grad", e)
            dx, dy = (self.expr(x, PREC["="]) for x in e.args[2:4])
            text = f"{base}Grad{tg.grad_suffix}({s}, {coord}, {dx}, {dy})"
        elif form == "proj":
            text = f"{base}Proj({s}, {coord})"
        elif form in ("lod", "bias"):
            suffix = ""
            if form == "lod" and stage_frag:
                self.require_extension("texture_lod_fragment", e)
                suffix = tg.frag_lod_suffix
            coords, last = self.split_coord(cpost, dims, op.pieces)
            text = f"{base}{'Lod' + suffix if form == 'lod' else ''}({s}, {coords}, {last})"
        else:
            raise AssertionError(form)
        if shadow:
            # shadow2D's vec4 follows DEPTH_TEXTURE_MODE ((r, 0, 0, 1) in a core context, (r, r, r, 1)
            # by default in a compatibility one); Cg's result is the comparison in all four lanes, as
            # cgc's GLSL 3.30 writes it and texture() on 1.30+ gives: take r and replicate it
            text = f"vec4({text}.x)"
        return text, PREC["primary"]

    def split_coord(self, cpost: str, dims, pieces=()) -> tuple[str, str]:
        """(the first `dims` components, the w component) of a float4 texture coordinate (printed:
        `cpost`): its pieces where the lowering found them (Lookup.pieces), else two swizzles of it."""
        if pieces:
            head, last = pieces
            if len(head) == 1:
                coords = self.expr(head[0], PREC["="])
            else:
                coords = f"{glsl_vec(dims)}({', '.join(self.expr(a, PREC['=']) for a in head)})"
            return coords, self.expr(last, PREC["="])
        return f"{cpost}.{'xyzw'[:dims]}", f"{cpost}.w"

    def lookup_once(self, e, op):
        """A lookup that reads its coordinate twice (`textureLod(s, c.xy, c.w)`) given one with side
        effects (Lookup.once): a helper takes the coordinate as its argument, so it is evaluated once."""
        sampler = self.sampler_type(e.args[0].ty, op.shadow)
        ctype = self.type_name(e.args[1].ty, False)
        body = self.texture(e, op, ("s", "c"))[0]
        name = f"cg_{e.name}"
        self.raw_helpers[f"{name}/{sampler}/{ctype}"] = (f"vec4 {name}({sampler} s, {ctype} c)\n{{\n"
                                                        f"    return {body};\n}}")
        return f"{name}({self.expr(e.args[0], PREC['='])}, {self.expr(e.args[1], PREC['='])})", PREC["primary"]

    def texture_1d_as_2d(self, e, form, shadow):
        """OpenGL ES has no 1D textures: the sampler is a 2D texture one texel high.

        Each form is a small helper function, so the coordinate expression is
        evaluated once however many of its components the lookup needs."""
        if not getattr(self, "_warned_1d", False):
            self._warned_1d = True
            self.sink.warning(e.span, f"{e.name}(): OpenGL ES has no 1D textures; the sampler becomes a "
                              "sampler2D that the application fills with a texture one texel high",
                              code="emulated")
        if shadow or form not in ("plain", "proj", "lod", "bias", "grad"):
            self.unsupported(e.span, f"{e.name}() on a 1D texture has no OpenGL ES equivalent")
        c = e.args[1]
        n = c.ty.size
        ct = glsl_vec(n)
        s = self.expr(e.args[0], PREC["="])
        if form == "plain":       # the coordinate is used once: no helper needed
            fn = "texture" if self.target.modern_texture else "texture2D"
            return f"{fn}({s}, vec2({self.expr(c, PREC['='])}, 0.5))", PREC["primary"]
        if form == "grad":
            if self.target.modern_texture:
                fn = "textureGrad"
            else:
                self.require_extension("texture_grad", e)
                fn = f"texture2DGrad{self.target.grad_suffix}"
            x, dx, dy = (self.expr(a, PREC["="]) for a in e.args[1:4])
            return f"{fn}({s}, vec2({x}, 0.5), vec2({dx}, 0.0), vec2({dy}, 0.0))", PREC["primary"]
        tex = "texture" if self.target.modern_texture else "texture2D"
        lod = "textureLod" if self.target.modern_texture else "texture2DLod" + (
            self.target.frag_lod_suffix if self.prog.stage == "fragment" else "")
        if form == "lod" and not self.target.modern_texture and self.prog.stage == "fragment":
            self.require_extension("texture_lod_fragment", e)
        sources = {
            "proj": f"vec4 cg_tex1Dproj(sampler2D s, {ct} c)\n{{\n"
                    f"    return {tex}(s, vec2(c.x / c.{'y' if n == 2 else 'w'}, 0.5));\n}}",
            "lod": f"vec4 cg_tex1Dlod(sampler2D s, vec4 c)\n{{\n    return {lod}(s, vec2(c.x, 0.5), c.w);\n}}",
            "bias": f"vec4 cg_tex1Dbias(sampler2D s, vec4 c)\n{{\n    return {tex}(s, vec2(c.x, 0.5), c.w);\n}}",
        }
        name = {"plain": "cg_tex1D", "proj": "cg_tex1Dproj", "lod": "cg_tex1Dlod", "bias": "cg_tex1Dbias",
                "grad": "cg_tex1Dgrad"}[form]
        self.raw_helpers[f"{name}/{ct}"] = sources[form]
        args = ", ".join(self.expr(a, PREC["="]) for a in e.args)
        return f"{name}({args})", PREC["primary"]

    def texture_cube_proj(self, e):
        """texCUBEproj: GLSL has no projective cube lookup; divide the direction by w."""
        fn = "texture" if self.target.modern_texture else "textureCube"
        self.raw_helpers["cg_texCUBEproj"] = ("vec4 cg_texCUBEproj(samplerCube s, vec4 c)\n{\n"
                                              f"    return {fn}(s, c.xyz / c.w);\n}}")
        return f"cg_texCUBEproj({self.expr(e.args[0], PREC['='])}, {self.expr(e.args[1], PREC['='])})", PREC["primary"]

    def require_extension(self, feature, e):
        ext = self.target.extensions.get(feature)
        if ext is None:
            self.unsupported(e.span, f"{e.name}() is not available")
        self.extensions.add(ext)

