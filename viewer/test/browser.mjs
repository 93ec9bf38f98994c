// Shared by the browser tests of the page of `torq view`: Debian's headless Chromium with the
// flags this machine needs, and a page opened with its errors and requests recorded.
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

// Debian's Chromium as root on a machine with no network: no sandbox, none of its background
// connections; SwiftShader gives WebGL without a GPU.
const launchOptions = {
  executablePath: '/usr/bin/chromium',
  args: [
    '--headless', '--no-sandbox', '--disable-gpu', '--use-angle=swiftshader',
    '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
  ],
};

/// Debian's Chromium, driven by the playwright-core of the build tree's packages.
export async function launchBrowser(nodeModules) {
  const { chromium } = createRequire(path.join(nodeModules, 'x.js'))('playwright-core');
  return chromium.launch(launchOptions);
}

/// Opens a page of torq view and waits for its viewer. Collects console errors, uncaught
/// exceptions and dialogs, and refuses (and records) every request that leaves the file.
export async function openPage(browser, html) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  const requests = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(message.text());
  });
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('dialog', (dialog) => {
    errors.push(`dialog: ${dialog.message()}`);
    dialog.dismiss();
  });
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:') || url.startsWith('data:') || url.startsWith('blob:')) return route.continue();
    requests.push(url);
    return route.abort();
  });
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.torqViewer !== undefined, null, { timeout: 20000 });
  return { page, context, errors, requests };
}

