// The messages between the page and the training worker, named once.
//
// page -> worker
//   INIT   {preset, overrides}  build a Playground (overrides: any config fields, JSON object)
//   START / PAUSE               train / stop training (the worker yields between chunks)
//   RESET  {preset, overrides}  a new run
//   APPLY  {overrides}          slider changes, applied from the next episode
//   MODE   {mode}               'watch' (real time, 10 steps/s) or 'fast'
//   SAVE                        ask for the model bytes
//   LOAD   {bytes}              load a .safetensors model (the run goes on either way)
//   PLAY   {on, seed}           steer the target yourself (training pauses)
//   STEER  {dx, dy}             the direction you steer (arrow keys, touch)
//   SCRIPTED {policy}           replay one episode of a scripted team ('greedy', 'encircle')
//   SANDBOX {config, inputs}    eqs. 10-14 over a hand-made episode sequence (schema.sandbox)
// worker -> page
//   READY  {schema, config}     the Playground exists; config is the full resolved config
//   ROWS   {rows}               finished episodes, Float32Array of schema.metrics.columns each
//   STATUS {episodes, steps, updates, stepsPerSec, updatesPerSec, running, finished}
//   FRAMES {frames, kind}       kind 'watch' (one frame), 'greedy' (an episode), 'play',
//                               'scripted-greedy' / 'scripted-encircle' (a scripted team's episode)
//   EMOTION {terms}             play mode: the running episode's eqs. 10-14 numbers
//   SAVED  {bytes}              model bytes
//   LOADED {}                   a model was loaded
//   APPLIED {episode}           the episode from which an APPLY takes effect
//   SANDBOXED {outputs | error} the sandbox's H, E, C per episode (schema.sandbox.outputs)
//   ERROR  {message}            the core's message; nothing computed is lost
export const MSG = Object.freeze({
  INIT: 'init', START: 'start', PAUSE: 'pause', RESET: 'reset', APPLY: 'apply', MODE: 'mode',
  SAVE: 'save', LOAD: 'load', PLAY: 'play', STEER: 'steer', SANDBOX: 'sandbox', SCRIPTED: 'scripted',
  READY: 'ready', ROWS: 'rows', STATUS: 'status', FRAMES: 'frames', EMOTION: 'emotion',
  SAVED: 'saved', LOADED: 'loaded', APPLIED: 'applied', SANDBOXED: 'sandboxed', ERROR: 'error',
});

export const STEPS_PER_SECOND = 10; // dt = 0.1 s: watch mode is real time
