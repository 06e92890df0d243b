// The lifecycle every browser test file shares: one `vite preview` and one Chromium for the
// file, started before its first test and stopped after its last (kept out of harness.mjs,
// which the benchmarks import too: they are scripts, not test files).
import { before, after } from 'node:test';
import { serve, browser, openPage } from './harness.mjs';

/**
 * Registers the file's before/after hooks and returns the session: `server` and `chrome` once
 * `before` has run, and `open(query, options)`, a fresh page at the server's `query`
 * (harness.mjs's `openPage`). `setup(s)`, if given, runs in the same hook once both are up (a
 * second root `before` of the file may run before this one's browser is).
 */
export function session(setup) {
  const s = { server: null, chrome: null };
  before(async () => {
    s.server = await serve();
    s.chrome = await browser();
    if (setup) await setup(s);
  });
  after(async () => {
    await s.chrome?.close();
    s.server?.stop();
  });
  s.open = (query = '', options = {}) => openPage(s.chrome, `${s.server.url}${query}`, options);
  return s;
}
