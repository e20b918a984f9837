#!/usr/bin/python3
"""The web monitor as a person uses it, in headless Chromium driven by Selenium: sign in with the
client token (a wrong one is refused), see a job's row and its progress move, pause it and see no
new tile start, see a frame's preview while it renders, resume it, see it done with every frame's
preview, requeue a frame, cancel another job, and the workers page. Then, without a browser, what
a cross-site request would send is refused: actions without the session's CSRF token, from
another origin, by GET, or without signing in."""

import argparse
import os
import re
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.common.exceptions import StaleElementReferenceException
from selenium.webdriver.common.by import By

# The process helpers are the deploy tests' (tests/deploy/tessera_processes.py).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "deploy"))
from tessera_processes import CLIENT_TOKEN, WORKER_TOKEN, Farm, free_port  # noqa: E402

FRAMES = 3


def wait_for(what, condition, seconds=120, interval=0.2):
    """Polls `condition` until it returns something true; fails naming `what`."""
    deadline = time.monotonic() + seconds
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(interval)


def browser(root):
    options = Options()
    options.binary_location = "/usr/bin/chromium"
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1280,900", f"--user-data-dir={root}/chromium"):
        options.add_argument(argument)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def steady(read, attempts=5):
    """`read()`, again if the page refreshed itself (every two seconds) while it was read."""
    for attempt in range(attempts):
        try:
            return read()
        except StaleElementReferenceException:
            if attempt == attempts - 1:
                raise
            time.sleep(0.1)


class Page:
    """What the browser shows, read the way a person reads it (text of rows and cells)."""

    def __init__(self, driver, base):
        self.driver, self.base = driver, base

    def open(self, path):
        self.driver.get(self.base + path)

    def text(self, css):
        def read():
            elements = self.driver.find_elements(By.CSS_SELECTOR, css)
            return elements[0].text if elements else ""
        return steady(read)

    def job_row(self, job):
        self.open("/jobs")
        return steady(lambda: [cell.text for cell in self.driver.find_elements(
            By.CSS_SELECTOR, f'tr[data-job="{job}"] td')])

    def job_tiles(self, job):
        """(done, total) from the job page's summary, as printed."""
        self.open(f"/jobs/{job}")
        match = re.search(r"(\d+)/(\d+) tiles", self.text("#summary"))
        assert match, "no tile count on the job page: " + self.text("main")
        return int(match.group(1)), int(match.group(2))

    def state(self, job):
        self.open(f"/jobs/{job}")
        return self.text("#state")

    def click(self, label, within=""):
        def press():
            buttons = [b for b in self.driver.find_elements(By.CSS_SELECTOR, within + " button")
                       if b.text == label]
            assert buttons, f"no '{label}' button on {self.driver.current_url}"
            buttons[0].click()
        steady(press)

    def shot(self, name):
        directory = os.environ.get("TESSERA_MONITOR_SCREENSHOTS")
        if directory:
            self.driver.save_screenshot(os.path.join(directory, f"monitor-{name}.png"))


def preview_sizes(driver):
    """Frame number -> natural width of its preview image, for the images that loaded."""
    def read():
        sizes = {}
        for row in driver.find_elements(By.CSS_SELECTOR, "#frames tr[data-frame]"):
            images = row.find_elements(By.CSS_SELECTOR, "img.preview")
            if images and images[0].get_property("complete"):
                width = images[0].get_property("naturalWidth")
                if width:
                    sizes[int(row.get_attribute("data-frame"))] = width
        return sizes
    return steady(read)


def request(base, path, data=None, headers=None, method=None):
    """(status, body) of a request sent without a browser; redirects are not followed."""

    class NoRedirect(urllib.request.HTTPRedirectHandler):
        def redirect_request(self, *args, **kwargs):
            return None

    body = urllib.parse.urlencode(data).encode() if data is not None else None
    req = urllib.request.Request(base + path, data=body, headers=headers or {}, method=method)
    try:
        with urllib.request.build_opener(NoRedirect).open(req, timeout=30) as reply:
            return reply.status, reply.read().decode()
    except urllib.error.HTTPError as error:
        return error.code, error.read().decode()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--scene", required=True)
    args = parser.parse_args()
    for path in ("/usr/bin/chromium", "/usr/bin/chromedriver"):
        if not os.path.exists(path):
            raise SystemExit(f"{path} is missing: run deploy/install-deps.sh (chromium, "
                             "chromium-driver)")
    with Farm(args.binary) as farm:
        driver = None
        try:
            driver = browser(farm.root)
            run(farm, driver, args.scene)
        except Exception:
            for name in ("master", "worker"):
                if os.path.exists(os.path.join(farm.root, name + ".log")):
                    print(f"--- {name} log (tail) ---\n" + farm.log(name)[-4000:])
            raise
        finally:
            if driver:
                driver.quit()
    print("monitor_browser: all checks passed")


def run(farm, driver, scene):
    monitor_port = free_port()
    _, address = farm.start_master(extra=["--lease-seconds", "5", "--heartbeat-ms", "500",
                                          "--monitor-listen", f"127.0.0.1:{monitor_port}"])
    base = f"http://127.0.0.1:{monitor_port}"
    page = Page(driver, base)

    # Signing in: the pages need the client token; a wrong one is refused.
    page.open("/jobs")
    assert "/login" in driver.current_url, "the jobs page was shown without signing in"
    driver.find_element(By.ID, "token").send_keys("not-the-token")
    driver.find_element(By.ID, "sign-in").click()
    assert "not the client token" in page.text(".error"), page.text("main")
    driver.find_element(By.ID, "token").send_keys(WORKER_TOKEN)
    driver.find_element(By.ID, "sign-in").click()
    assert "not the client token" in page.text(".error"), "the worker token signed in"
    driver.find_element(By.ID, "token").send_keys(CLIENT_TOKEN)
    driver.find_element(By.ID, "sign-in").click()
    assert driver.current_url.endswith("/jobs"), driver.current_url
    assert page.text("#no-jobs") == "No jobs."

    # A job submitted before any worker: its row shows it queued at 0 tiles.
    submit = ["submit", scene, "--master", address, "-o", "shot.####.exr",
              "--res", "320x240", "--tile-size", "32", "--spp", "16"]
    job = farm.run(submit + ["--frames", f"1-{FRAMES}", "--name", "<b>shot</b>"]).split()[0]
    assert re.fullmatch(r"j-\d+", job), job
    row = page.job_row(job)
    assert row[0] == job and row[1] == "<b>shot</b>" and row[2] == "QUEUED", row
    done, total = page.job_tiles(job)
    assert done == 0 and total == FRAMES * 10 * 8, (done, total)
    page.shot("queued")

    # A worker starts; the progress moves. Pause once some tiles are in.
    farm.start_worker(address)
    first = wait_for("the first tiles", lambda: page.job_tiles(job)[0] > 0 and page.job_tiles(job))
    page.open(f"/jobs/{job}")
    page.click("Pause")
    assert page.text("#state") == "PAUSED", page.text("main")
    # Leased tiles finish; then nothing new starts while paused.
    page.open("/workers")
    wait_for("the worker to go idle", lambda: page.open("/workers") or
             page.text("#workers td.state") == "IDLE")
    paused_at = page.job_tiles(job)[0]
    assert first[0] <= paused_at < total, (first, paused_at, total)
    page.open("/workers")
    tiles_cell = page.text("#workers td.tiles")
    assert int(tiles_cell) == paused_at, (tiles_cell, paused_at)
    page.shot("workers")
    time.sleep(2)  # a paused job must stay put: two refreshes later it has the same count
    assert page.job_tiles(job)[0] == paused_at, "a paused job got new tiles"
    # The frame being rendered shows the tiles so far as a preview.
    page.open(f"/jobs/{job}")
    sizes = wait_for("a preview of the frame in progress", lambda: preview_sizes(driver))
    assert all(width == 320 for width in sizes.values()), sizes
    page.shot("paused")

    page.click("Resume")
    assert page.text("#state") in ("RUNNING", "DONE"), page.text("main")
    seen = set()

    def finished():
        done_now = page.job_tiles(job)[0]
        seen.add(done_now)
        return page.text("#state") == "DONE"

    wait_for("the job to finish", finished, seconds=300, interval=0.5)
    assert len(seen | {paused_at}) >= 2 and max(seen) == total, (seen, total)
    page.open(f"/jobs/{job}")
    states = steady(lambda: [row.find_element(By.CSS_SELECTOR, "td.state").text for row in
                             driver.find_elements(By.CSS_SELECTOR, "#frames tr[data-frame]")])
    assert states == ["assembled"] * FRAMES, states
    sizes = wait_for("every frame's preview", lambda: len(preview_sizes(driver)) == FRAMES
                     and preview_sizes(driver))
    assert all(width == 320 for width in sizes.values()), sizes
    row = page.job_row(job)
    assert row[2] == "DONE" and f"{total}/{total} tiles (100%)" in row[3], row
    page.shot("jobs")
    page.open(f"/jobs/{job}")
    page.shot("job")

    # Requeue frame 2 of the finished job: it renders again and the job ends done again.
    page.open(f"/jobs/{job}")
    page.click("Requeue", within='tr[data-frame="2"]')
    assert page.text("#state") == "RUNNING", page.text("main")
    wait_for("the requeued frame", lambda: page.state(job) == "DONE", seconds=300)

    # A second job cancelled from its page.
    other = farm.run(submit + ["--frames", "1", "--name", "other"]).split()[0]
    page.open(f"/jobs/{other}")
    page.click("Cancel")
    assert page.text("#state") == "CANCELLED", page.text("main")
    assert page.job_row(other)[2] == "CANCELLED"

    # Without a browser: what a forged cross-site request can send is refused.
    session = driver.get_cookie("tessera_session")
    assert session and session["httpOnly"] and session.get("sameSite") == "Strict", session
    cookie = {"Cookie": f"tessera_session={session['value']}"}
    page.open(f"/jobs/{job}")
    csrf = driver.find_element(By.CSS_SELECTOR, 'input[name="csrf"]').get_attribute("value")
    origin = {"Origin": base}
    assert request(base, f"/jobs/{job}/pause", {}, {**cookie, **origin})[0] == 403
    assert request(base, f"/jobs/{job}/pause", {"csrf": "0" * 32}, {**cookie, **origin})[0] == 403
    assert request(base, f"/jobs/{job}/pause", {"csrf": csrf},
                   {**cookie, "Origin": "http://evil.example"})[0] == 403
    assert request(base, f"/jobs/{job}/pause", {"csrf": csrf}, cookie)[0] == 403  # no origin
    assert request(base, f"/jobs/{job}/pause", {"csrf": csrf}, {"Origin": base})[0] == 401
    assert request(base, f"/jobs/{job}/pause", None, {**cookie, **origin})[0] == 405  # a GET
    assert request(base, "/jobs", None, {})[0] == 303  # to the sign-in page
    assert request(base, f"/jobs/{job}/frames/1/preview.png", None, {})[0] == 401
    assert request(base, "/jobs", None, {"Authorization": "Bearer " + WORKER_TOKEN})[0] == 303
    assert request(base, "/login", {"token": CLIENT_TOKEN},
                   {"Origin": "http://evil.example"})[0] == 403
    assert page.state(job) == "DONE", "a refused request changed the job"
    # The token in a header needs no cookie (a script; a browser cannot forge the header).
    bearer = {"Authorization": "Bearer " + CLIENT_TOKEN}
    assert request(base, f"/jobs/{job}/pause", {}, bearer)[0] == 303
    status, html = request(base, "/jobs", None, bearer)
    assert status == 200 and "&lt;b&gt;shot&lt;/b&gt;" in html and "<b>shot</b>" not in html
    # The pages load nothing from elsewhere.
    assert not re.search(r'(src|href)="(https?:)?//', html), "an outside asset"


if __name__ == "__main__":
    sys.exit(main())
