// Freed objects and borrowed methods. The generated bindings throw "null
// pointer passed to rust" for any use of a freed Hand or Viewer, a second
// free() included, and run a method called on an object of the other class
// on that object's memory. Here a second free() does nothing (as closing
// twice does), any other use of a freed object says it was freed, and a
// method called on anything but its own class's objects is a TypeError.

const GUARDED = Symbol('sweephand.guarded');

/** Wraps the prototype of the generated class `cls` (named `name` in messages). */
export function guardFreed(cls, name) {
  const proto = cls.prototype;
  if (proto[GUARDED]) return;
  proto[GUARDED] = true;
  const free = proto.free;
  proto.free = function free_() {
    if (this instanceof cls && this.__wbg_ptr) free.call(this);
  };
  if (Symbol.dispose) proto[Symbol.dispose] = proto.free;
  // A method called on something else (`Viewer.prototype.undo.call(hand)`)
  // would read that object's memory as this class's.
  const live = (f) =>
    function guarded() {
      if (!(this instanceof cls)) throw new TypeError(`not a ${name}: a ${name} method was called on ${this === null || typeof this !== 'object' ? String(this) : (this.constructor?.name ?? 'an object')}`);
      if (this.__wbg_ptr === undefined) throw new TypeError(`not a ${name} made by sweephand (Object.create does not make one)`);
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
