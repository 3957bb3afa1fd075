// Freed objects. The generated bindings throw "null pointer passed to rust"
// for any use of a freed Hand or Viewer, a second free() included. Here a
// second free() does nothing (as closing twice does), and any other use
// says which object was freed.

const GUARDED = Symbol('sweephand.guarded');

/** Wraps the prototype of the generated class `cls` (named `name` in messages). */
export function guardFreed(cls, name) {
  const proto = cls.prototype;
  if (proto[GUARDED]) return;
  proto[GUARDED] = true;
  const free = proto.free;
  proto.free = function free_() {
    if (this.__wbg_ptr !== 0) free.call(this);
  };
  if (Symbol.dispose) proto[Symbol.dispose] = proto.free;
  const live = (f) =>
    function guarded() {
      if (this.__wbg_ptr === 0) throw new Error(`this ${name} was freed (free() was called on it); make a new one`);
      return f.apply(this, arguments);
    };
  for (const key of Object.getOwnPropertyNames(proto)) {
    if (key === 'constructor' || key === 'free' || key.startsWith('__')) continue;
    const d = Object.getOwnPropertyDescriptor(proto, key);
    if (typeof d.value === 'function') d.value = live(d.value);
    if (d.get) d.get = live(d.get);
    if (d.set) d.set = live(d.set);
    Object.defineProperty(proto, key, d);
  }
}
