import { openPage } from './harness.mjs';
const { page, problems, close } = await openPage(process.argv[2] || '/', { width: 1200, height: 760 });
try {
  await page.waitForFunction(() => window.__sweephand?.ready || window.__sweephand?.lastError, null, { timeout: 30000 });
  const cmds = process.argv[3] || '';
  if (cmds) await page.evaluate(cmds);
  await page.waitForTimeout(Number(process.argv[5] || 800));
  await page.screenshot({ path: process.argv[4] || '/tmp/shots/page.png' });
  console.log(JSON.stringify({ problems, err: await page.evaluate(() => window.__sweephand.lastError), frames: await page.evaluate(() => window.__sweephand.frames), hash: await page.evaluate(() => location.hash) }));
} finally { await close(); }
