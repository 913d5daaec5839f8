// Where the browser is: $CHROMIUM if set, else the first `chromium` / `chromium-browser` on PATH
// (scripts/setup.sh installs Debian's package). Never downloads one.
import { accessSync, constants } from 'node:fs';
import { delimiter, join } from 'node:path';

export function chromiumPath() {
  if (process.env.CHROMIUM) return process.env.CHROMIUM;
  for (const dir of (process.env.PATH || '').split(delimiter)) {
    for (const name of ['chromium', 'chromium-browser']) {
      const p = join(dir, name);
      try {
        accessSync(p, constants.X_OK);
        return p;
      } catch {
        // not here
      }
    }
  }
  throw new Error('no chromium on PATH: run `bash scripts/setup.sh` (it installs Debian\'s chromium) or set CHROMIUM');
}

export const CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'];
